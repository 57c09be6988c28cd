# sim: the world interface strategies use, and its Bullet implementation (sim/bullet/). Bullet is
# Debian's single-precision build (pkg-config `bullet`); tests/sim checks sizeof(btScalar).
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
add_library(ihm_sim
  object_spec.cc
  bullet/bullet_world.cc
  bullet/convex_decomposition.cc
)
add_library(ihm::sim ALIAS ihm_sim)
target_link_libraries(ihm_sim PUBLIC ihm::core ihm::fixtures PRIVATE PkgConfig::BULLET ihm_warnings)
# Bullet's headers shadow and cast freely.
set_source_files_properties(bullet/bullet_world.cc bullet/convex_decomposition.cc PROPERTIES COMPILE_OPTIONS "-Wno-shadow;-Wno-pedantic;-Wno-unused-parameter")
