# sweep: many trials of a suite, in parallel, resumable, sharded; and the one checked trial that
# run, sweep and demo share. Orchestration only: the physics, rules and metrics live elsewhere.
add_library(ihm_sweep
  checked_trial.cc
  suite.cc
  sweep_plan.cc
  manifest.cc
  results_file.cc
  sweep_runner.cc
)
add_library(ihm::sweep ALIAS ihm_sweep)
target_link_libraries(ihm_sweep
  PUBLIC ihm::core ihm::rules ihm::scoring ihm::strategies
  PRIVATE ihm::sim ihm_warnings)
