#!/usr/bin/env bash
# Builds the fuzzers with clang (preset `fuzz`, in build/fuzz) and runs them for SECONDS in all
# (default 30: two thirds on the log reader and rule checker, one third on the task and trial
# readers), each on its seed corpus in tests/fuzz/corpus/. Exits non-zero when one finds a crash,
# a hang or a leak; the input that did it is left in build/fuzz/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
cmake --preset fuzz > build-fuzz-configure.log 2>&1 || { cat build-fuzz-configure.log; exit 1; }
rm -f build-fuzz-configure.log
cmake --build --preset fuzz --target log_fuzzer record_fuzzer
cd build/fuzz
for target in log record; do
  mkdir -p "corpus-$target"
  cp -n ../../tests/fuzz/corpus/"$target"/* "corpus-$target"/ 2>/dev/null || true
done
./bin/log_fuzzer -max_total_time=$((seconds * 2 / 3)) -timeout=5 -rss_limit_mb=2048 -print_final_stats=1 corpus-log
./bin/record_fuzzer -max_total_time=$((seconds / 3)) -timeout=5 -rss_limit_mb=2048 -print_final_stats=1 corpus-record
