# render: replays logs into frames through EGL (no display), MP4 through libavcodec, PNG through
# libpng. Depends on core only (DESIGN.md §6).
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)

add_library(ihm_render
  egl_context.cc
  gl_renderer.cc
  image.cc
  video_writer.cc
  trial_renderer.cc
)
add_library(ihm::render ALIAS ihm_render)
target_link_libraries(ihm_render
  PUBLIC ihm::core
  PRIVATE OpenGL::OpenGL OpenGL::EGL PNG::PNG PkgConfig::LIBAV ihm_warnings)
