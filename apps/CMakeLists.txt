# apps: the ihmbench command line. main.cc is the only CLI11 translation unit; the commands
# themselves live in their own files and see plain option structs.
add_executable(ihmbench
  main.cc
  objects_command.cc
  paths.cc
  plan_command.cc
  tasks_commands.cc
  tasks_adapt_command.cc
  tasks_generate_command.cc
  check_command.cc
  logs_import_command.cc
  compare_command.cc
  demo_command.cc
  log_overlays.cc
  render_command.cc
  report_command.cc
  run_command.cc
  score_command.cc
  strategies_command.cc
  sweep_command.cc
  task_index.cc
  view_command.cc
)
target_link_libraries(ihmbench PRIVATE ihm::core ihm::scoring ihm::rules ihm::sim ihm::strategies ihm::planning ihm::render ihm::view ihm::trial ihm::sweep CLI11::CLI11 ihm_warnings)
target_compile_definitions(ihmbench PRIVATE IHM_SOURCE_ROOT="${IHM_SOURCE_ROOT}")
