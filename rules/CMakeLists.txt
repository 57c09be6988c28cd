# rules: the protocol's execution rules over ihmbench.log/1. Depends on core only, so it checks
# a log from any engine or from a real robot.
add_library(ihm_rules rule_checker.cc rule_set.cc hardware_audit.cc log_geometry.cc
  internal/step_state.cc internal/geometric_cross_check.cc)
add_library(ihm::rules ALIAS ihm_rules)
target_link_libraries(ihm_rules PUBLIC ihm::core PRIVATE ihm_warnings)
