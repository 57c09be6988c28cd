# strategies: what a trial does between its holds (the trial itself is trial/'s). They see
# sim::WorldView only, never an engine.
add_library(ihm_strategies
  auto_strategy.cc
  bimanual_strategy.cc
  dmg_strategy.cc
  internal/motion.cc
  internal/param_reader.cc
  internal/support_push.cc
  internal/toss_geometry.cc
  motion_planner.cc
  pivot_strategy.cc
  push_strategy.cc
  scripted_strategy.cc
  strategy_factory.cc
  toss_strategy.cc
)
add_library(ihm::strategies ALIAS ihm_strategies)
target_link_libraries(ihm_strategies PUBLIC ihm::core ihm::sim ihm::fixtures ihm::planning PRIVATE ihm_warnings)
# OMPL, in motion_planner.cc only: its config gives variables; its headers need Boost.
find_package(ompl REQUIRED)
target_include_directories(ihm_strategies SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(ihm_strategies PRIVATE ${OMPL_LIBRARIES})
