# The libFuzzer target (configure with the `fuzz` preset: clang, -fsanitize=fuzzer-no-link on the
# libraries). scripts/fuzz-logs.sh builds and runs it; CTest runs that for 30 s (label fuzz).
add_executable(log_fuzzer log_fuzzer.cc)
target_link_libraries(log_fuzzer PRIVATE ihm::rules ihm::core)
target_link_options(log_fuzzer PRIVATE -fsanitize=fuzzer)
