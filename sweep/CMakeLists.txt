# sweep: many trials of a suite, in parallel, resumable, sharded. Orchestration only: each trial
# is trial/'s.
add_library(ihm_sweep
  suite.cc
  sweep_plan.cc
  manifest.cc
  results_file.cc
  sweep_runner.cc
)
add_library(ihm::sweep ALIAS ihm_sweep)
target_link_libraries(ihm_sweep
  PUBLIC ihm::core ihm::rules ihm::scoring ihm::strategies ihm::trial
  PRIVATE ihm::sim ihm_warnings)
