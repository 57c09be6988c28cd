#!/usr/bin/env bash
# Builds the log fuzzer with clang (preset `fuzz`, in build/fuzz) and runs it for SECONDS
# (default 30) on the seed corpus in tests/fuzz/corpus/log. Exits non-zero when it finds a crash,
# a hang or a leak; the input that did it is left in build/fuzz/.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-30}"
cmake --preset fuzz > build-fuzz-configure.log 2>&1 || { cat build-fuzz-configure.log; exit 1; }
rm -f build-fuzz-configure.log
cmake --build --preset fuzz --target log_fuzzer
mkdir -p build/fuzz/corpus
cp -n tests/fuzz/corpus/log/* build/fuzz/corpus/ 2>/dev/null || true
cd build/fuzz
./bin/log_fuzzer -max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -print_final_stats=1 corpus
