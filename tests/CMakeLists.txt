ihm_add_test(NAME core_pose_test SOURCES core/pose_test.cc LIBS ihm::core)
ihm_add_test(NAME core_mesh_io_test SOURCES core/mesh_io_test.cc LIBS ihm::core)
ihm_add_test(NAME include_direction_test SOURCES layering/include_direction_test.cc LIBS)
ihm_add_test(NAME core_task_test SOURCES core/task_test.cc LIBS ihm::core)
ihm_add_test(NAME core_scene_test SOURCES core/scene_test.cc LIBS ihm::core)
ihm_add_test(NAME core_trial_test SOURCES core/trial_test.cc LIBS ihm::core)
ihm_add_test(NAME core_log_test SOURCES core/log_test.cc LIBS ihm::core)
ihm_add_test(NAME core_paper_import_test SOURCES core/paper_import_test.cc LIBS ihm::core)
ihm_add_test(NAME core_sha256_test SOURCES core/sha256_test.cc LIBS ihm::core)
ihm_add_test(NAME core_mesh_distance_test SOURCES core/mesh_distance_test.cc LIBS ihm::core)
ihm_add_test(NAME core_recording_test SOURCES core/recording_test.cc LIBS ihm::core)
ihm_add_test(NAME apps_cli_test SOURCES apps/cli_test.cc LIBS)
add_dependencies(apps_cli_test ihmbench)
target_include_directories(apps_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
# The demo sweeps 570 trials (about 6 min on two cores): its own CTest entry, labelled slow.
set_tests_properties(apps_cli_test PROPERTIES ENVIRONMENT "GTEST_FILTER=-Cli.DemoRunsOnTheShippedData")
add_test(NAME apps_cli_demo_test COMMAND apps_cli_test --gtest_filter=Cli.DemoRunsOnTheShippedData)
ihm_add_test(NAME apps_bad_input_test SOURCES apps/bad_input_test.cc LIBS)
add_dependencies(apps_bad_input_test ihmbench)
target_include_directories(apps_bad_input_test PRIVATE ${PROJECT_SOURCE_DIR})
ihm_add_test(NAME sweep_parts_test SOURCES sweep/sweep_parts_test.cc LIBS ihm::sweep)
ihm_add_test(NAME apps_golden_cli_test SOURCES apps/golden_cli_test.cc LIBS)
add_dependencies(apps_golden_cli_test ihmbench)
target_include_directories(apps_golden_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
ihm_add_test(NAME apps_sweep_cli_test SOURCES apps/sweep_cli_test.cc LIBS)
add_dependencies(apps_sweep_cli_test ihmbench)
target_include_directories(apps_sweep_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
ihm_add_test(NAME apps_sweep_faults_test SOURCES apps/sweep_faults_test.cc LIBS)
add_dependencies(apps_sweep_faults_test ihmbench)
target_include_directories(apps_sweep_faults_test PRIVATE ${PROJECT_SOURCE_DIR})
ihm_add_test(NAME apps_tasks_adapt_cli_test SOURCES apps/tasks_adapt_cli_test.cc LIBS LABELS unit slow)
add_dependencies(apps_tasks_adapt_cli_test ihmbench)
target_include_directories(apps_tasks_adapt_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
ihm_add_test(NAME apps_tamper_cli_test SOURCES apps/tamper_cli_test.cc LIBS)
add_dependencies(apps_tamper_cli_test ihmbench)
target_include_directories(apps_tamper_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
ihm_add_test(NAME apps_hardware_cli_test SOURCES apps/hardware_cli_test.cc LIBS)
# ihmbench view's pages in headless Chromium (Debian's chromium, installed by install-deps.sh).
ihm_add_test(NAME apps_view_browser_test SOURCES apps/view_browser_test.cc LIBS ihm::render)
add_dependencies(apps_view_browser_test ihmbench)
target_include_directories(apps_view_browser_test PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(apps_hardware_cli_test ihmbench)
target_include_directories(apps_hardware_cli_test PRIVATE ${PROJECT_SOURCE_DIR})
set_tests_properties(apps_cli_demo_test PROPERTIES LABELS "unit;slow" TIMEOUT 1800)
ihm_private_tmpdir(apps_cli_demo_test)
ihm_add_test(NAME scoring_pose_errors_test SOURCES scoring/pose_errors_test.cc LIBS ihm::scoring)
ihm_add_test(NAME scoring_object_model_test SOURCES scoring/object_model_test.cc LIBS ihm::scoring)
ihm_add_test(NAME scoring_contact_error_test SOURCES scoring/contact_error_test.cc LIBS ihm::scoring)
ihm_add_test(NAME scoring_statistics_test SOURCES scoring/statistics_test.cc LIBS ihm::scoring)
ihm_add_test(NAME scoring_trial_scorer_test SOURCES scoring/trial_scorer_test.cc LIBS ihm::scoring)
ihm_add_test(NAME scoring_report_test SOURCES scoring/report_test.cc LIBS ihm::scoring)
ihm_add_test(NAME rules_rule_checker_test SOURCES rules/rule_checker_test.cc LIBS ihm::rules)
ihm_add_test(NAME rules_hardware_audit_test SOURCES rules/hardware_audit_test.cc LIBS ihm::rules)
ihm_add_test(NAME rules_rule_set_test SOURCES rules/rule_set_test.cc LIBS ihm::rules)
ihm_add_test(NAME rules_log_geometry_test SOURCES rules/log_geometry_test.cc LIBS ihm::rules)
ihm_add_test(NAME view_trial_page_test SOURCES view/trial_page_test.cc LIBS ihm::view)

# The code style as a test: every C++ file as clang-format writes it (.clang-format).
add_test(NAME style_format_check COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
set_tests_properties(style_format_check PROPERTIES LABELS "style")
# And clang-tidy's curated checks (.clang-tidy) over strategies/, trial/ and sweep/ (about 2 min).
add_test(NAME style_tidy_check COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-tidy.sh ${CMAKE_BINARY_DIR})
set_tests_properties(style_tidy_check PROPERTIES LABELS "style" TIMEOUT 900)

# 30 s of fuzzing the log reader and rule checker (builds its own clang tree in build/fuzz).
find_program(IHM_CLANGXX clang++)
if(IHM_CLANGXX)
  add_test(NAME rules_log_fuzz COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz-logs.sh 30)
  set_tests_properties(rules_log_fuzz PROPERTIES LABELS "fuzz" TIMEOUT 900)
endif()
ihm_add_test(NAME sim_bullet_world_test SOURCES sim/bullet_world_test.cc LIBS ihm::sim)
# Tests a Bullet piece of sim/bullet/ against Bullet's own SAT, so it links Bullet itself.
ihm_add_test(NAME sim_box_hull_collision_test SOURCES sim/box_hull_collision_test.cc LIBS ihm::sim PkgConfig::BULLET)
# Also the box-compound algorithm against the compound algorithm, on the world's body pairs.
ihm_add_test(NAME sim_compound_collision_test SOURCES sim/compound_collision_test.cc LIBS ihm::sim PkgConfig::BULLET)
ihm_add_test(NAME sim_impulse_solver_test SOURCES sim/impulse_solver_test.cc LIBS ihm::sim PkgConfig::BULLET)
ihm_add_test(NAME sim_rest_judge_test SOURCES sim/rest_judge_test.cc LIBS ihm::sim)
ihm_add_test(NAME sim_hand_limiter_test SOURCES sim/hand_limiter_test.cc LIBS ihm::sim)
ihm_add_test(NAME sim_hardware_limits_test SOURCES sim/hardware_limits_test.cc LIBS ihm::sim)
ihm_add_test(NAME sim_contact_reduction_test SOURCES sim/contact_reduction_test.cc LIBS ihm::sim PkgConfig::BULLET)
ihm_add_test(NAME sim_planar_geometry_test SOURCES sim/planar_geometry_test.cc LIBS ihm::sim)
ihm_add_test(NAME sim_box2d_world_test SOURCES sim/box2d_world_test.cc LIBS ihm::sim)
ihm_add_test(NAME trial_protocol_test SOURCES trial/protocol_test.cc LIBS ihm::trial ihm::rules ihm::sim)
ihm_add_test(NAME trial_judged_trial_test SOURCES trial/judged_trial_test.cc LIBS ihm::trial ihm::sim)
ihm_add_test(NAME strategies_cheats_test SOURCES strategies/cheats_test.cc LIBS ihm::strategies ihm::trial ihm::rules ihm::sim)
ihm_add_test(NAME planning_antipodal_grasps_test SOURCES planning/antipodal_grasps_test.cc LIBS ihm::planning)
# About 30 s (12 objects × 5.5 s simulated): in CI, labelled slow so `ctest -LE slow` skips it locally.
ihm_add_test(NAME sim_paper_objects_hold_test SOURCES sim/paper_objects_hold_test.cc LIBS ihm::sim ihm::planning LABELS unit slow)
ihm_add_test(NAME scoring_surface_distance_test SOURCES scoring/surface_distance_test.cc LIBS ihm::scoring)
ihm_add_test(NAME sim_convex_decomposition_test SOURCES sim/convex_decomposition_test.cc LIBS ihm::sim)
ihm_add_test(NAME planning_primitive_tasks_test SOURCES planning/primitive_tasks_test.cc LIBS ihm::planning)
ihm_add_test(NAME planning_task_adaptation_test SOURCES planning/task_adaptation_test.cc LIBS ihm::planning)
ihm_add_test(NAME planning_manipulation_graph_test SOURCES planning/manipulation_graph_test.cc LIBS ihm::planning ihm::scoring)
ihm_add_test(NAME strategies_pivot_strategy_test SOURCES strategies/pivot_strategy_test.cc LIBS ihm::strategies ihm::trial ihm::rules ihm::sim)
ihm_add_test(NAME render_trial_renderer_test SOURCES render/trial_renderer_test.cc LIBS ihm::render)

# A single-node Slurm cluster on localhost runs a 2-shard array sweep and the merge (root; installs
# slurm-wlm and munge when missing, about 25 s the first time).
add_test(NAME sweep_slurm_test COMMAND ${PROJECT_SOURCE_DIR}/tests/slurm/slurm_sweep_test.sh
         $<TARGET_FILE:ihmbench> ${PROJECT_SOURCE_DIR})
set_tests_properties(sweep_slurm_test PROPERTIES LABELS "slurm" TIMEOUT 600 SKIP_RETURN_CODE 77)
ihm_add_test(NAME strategies_push_strategy_test SOURCES strategies/push_strategy_test.cc LIBS ihm::strategies ihm::trial ihm::rules ihm::sim)
ihm_add_test(NAME strategies_motion_planner_test SOURCES strategies/motion_planner_test.cc LIBS ihm::strategies ihm::trial)
ihm_add_test(NAME strategies_auto_strategy_test SOURCES strategies/auto_strategy_test.cc LIBS ihm::strategies ihm::trial ihm::sim)
ihm_add_test(NAME strategies_toss_strategy_test SOURCES strategies/toss_strategy_test.cc LIBS ihm::strategies ihm::trial ihm::rules ihm::sim)

# The tests CI runs again under AddressSanitizer and UndefinedBehaviorSanitizer (the asan-ubsan
# workflow): those that take at most about two minutes in its debug build. The ones that simulate
# many trials or search large graphs (the CLI's sweeps, most strategies, the planners) take 2-20
# minutes there and run in the release workflow only.
set(IHM_SANITIZED_TESTS
  core_pose_test core_task_test core_scene_test core_mesh_io_test core_log_test core_trial_test
  core_sha256_test core_paper_import_test core_mesh_distance_test core_recording_test
  include_direction_test
  sweep_parts_test
  scoring_pose_errors_test scoring_object_model_test scoring_contact_error_test
  scoring_statistics_test scoring_trial_scorer_test scoring_report_test scoring_surface_distance_test
  rules_hardware_audit_test rules_rule_set_test rules_rule_checker_test rules_log_geometry_test
  sim_box_hull_collision_test sim_compound_collision_test sim_impulse_solver_test
  sim_rest_judge_test sim_hand_limiter_test sim_hardware_limits_test sim_contact_reduction_test
  sim_planar_geometry_test sim_box2d_world_test sim_bullet_world_test sim_convex_decomposition_test
  trial_judged_trial_test trial_protocol_test planning_task_adaptation_test
  strategies_pivot_strategy_test render_trial_renderer_test)
foreach(test ${IHM_SANITIZED_TESTS})
  set_property(TEST ${test} APPEND PROPERTY LABELS sanitize)
endforeach()
