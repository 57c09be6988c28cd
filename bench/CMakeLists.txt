# Benchmarks (Google Benchmark); figures are quoted in the README. Not run by the tests.
add_executable(scoring_bench scoring_bench.cc)
target_link_libraries(scoring_bench PRIVATE ihm::scoring benchmark::benchmark ihm_warnings)
target_compile_definitions(scoring_bench PRIVATE IHM_SOURCE_ROOT="${IHM_SOURCE_ROOT}")

add_executable(sim_bench sim_bench.cc)
target_link_libraries(sim_bench PRIVATE ihm::strategies ihm::trial ihm::sim ihm::planning benchmark::benchmark ihm_warnings)
target_compile_definitions(sim_bench PRIVATE IHM_SOURCE_ROOT="${IHM_SOURCE_ROOT}")

add_executable(render_bench render_bench.cc)
target_link_libraries(render_bench PRIVATE ihm::render ihm::fixtures benchmark::benchmark ihm_warnings)
target_compile_definitions(render_bench PRIVATE IHM_SOURCE_ROOT="${IHM_SOURCE_ROOT}")

add_executable(sweep_bench sweep_bench.cc)
target_link_libraries(sweep_bench PRIVATE ihm::sweep benchmark::benchmark ihm_warnings)
target_compile_definitions(sweep_bench PRIVATE IHM_SOURCE_ROOT="${IHM_SOURCE_ROOT}")

add_executable(planning_bench planning_bench.cc)
target_link_libraries(planning_bench PRIVATE ihm::planning benchmark::benchmark ihm_warnings)
target_compile_definitions(planning_bench PRIVATE IHM_SOURCE_ROOT="${IHM_SOURCE_ROOT}")

add_executable(planar_bench planar_bench.cc)
target_link_libraries(planar_bench PRIVATE ihm::sweep ihm::scoring benchmark::benchmark ihm_warnings)
target_compile_definitions(planar_bench PRIVATE IHM_SOURCE_ROOT="${IHM_SOURCE_ROOT}")

# Bullet's own API too (sim/ finds it): the separating axis tests side by side.
add_executable(contact_bench contact_bench.cc)
target_link_libraries(contact_bench PRIVATE ihm::sim PkgConfig::BULLET benchmark::benchmark ihm_warnings)
set_source_files_properties(contact_bench.cc PROPERTIES COMPILE_OPTIONS "-Wno-shadow;-Wno-pedantic;-Wno-unused-parameter")

add_executable(rules_bench rules_bench.cc)
target_link_libraries(rules_bench PRIVATE ihm::rules benchmark::benchmark ihm_warnings)
target_compile_definitions(rules_bench PRIVATE IHM_SOURCE_ROOT="${IHM_SOURCE_ROOT}")
