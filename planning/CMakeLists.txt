# planning: geometry-only planners over object meshes (antipodal grasps, the Level III
# manipulation graph); no engine. Depends on core and fixtures.
add_library(ihm_planning
  antipodal_grasps.cc
  primitive_tasks.cc
  task_adaptation.cc
  manipulation_graph.cc
  in_hand_search.cc
  region_goal.cc
  graph_cache.cc
  dmg_task.cc
)
add_library(ihm::planning ALIAS ihm_planning)
target_link_libraries(ihm_planning PUBLIC ihm::core ihm::fixtures PRIVATE ihm_warnings)
