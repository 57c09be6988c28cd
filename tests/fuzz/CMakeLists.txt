# The libFuzzer targets (configure with the `fuzz` preset: clang, -fsanitize=fuzzer-no-link on the
# libraries). scripts/fuzz-logs.sh builds and runs them; CTest runs that for 30 s (label fuzz).
add_executable(log_fuzzer log_fuzzer.cc)
target_link_libraries(log_fuzzer PRIVATE ihm::rules ihm::core)
target_link_options(log_fuzzer PRIVATE -fsanitize=fuzzer)

add_executable(record_fuzzer record_fuzzer.cc)
target_link_libraries(record_fuzzer PRIVATE ihm::core)
target_link_options(record_fuzzer PRIVATE -fsanitize=fuzzer)
