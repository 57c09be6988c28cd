# view: a log replayed in the browser, one self-contained HTML page (three.js inline). Depends on
# core only; the page's script is view/viewer.js, read by the app with three.js.
add_library(ihm_view
  trial_page.cc
)
add_library(ihm::view ALIAS ihm_view)
target_link_libraries(ihm_view PUBLIC ihm::core PRIVATE ihm_warnings)
