# trial: the protocol end to end (setup, the 10 % rule, holds, strategy, record), the rules and
# metrics on its log, and the one judge of its outcome. run, sweep and demo all call it.
add_library(ihm_trial
  judge.cc
  judged_trial.cc
  protocol.cc
)
add_library(ihm::trial ALIAS ihm_trial)
target_link_libraries(ihm_trial
  PUBLIC ihm::core ihm::rules ihm::scoring ihm::sim ihm::strategies
  PRIVATE ihm::fixtures ihm::planning ihm_warnings)
