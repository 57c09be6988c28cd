#!/usr/bin/env bash
# Runs clang-tidy (.clang-tidy: bugprone, performance and the naming rules) over the parts a
# strategy and a trial live in: strategies/, trial/ and sweep/. Any finding fails. The build folder
# holds compile_commands.json:
#   scripts/check-tidy.sh build/release
# Only these parts: clang-tidy parses each file with Eigen, Bullet and OMPL's headers, 5-10 s a
# file on this machine, and the whole tree (about 150 files) would add 15 minutes to the tests.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:?usage: check-tidy.sh BUILD_DIR}"
tidy="$(command -v clang-tidy || command -v clang-tidy-14 || true)"
if [ -z "$tidy" ]; then
  echo "check-tidy: clang-tidy is not installed (scripts/install-deps.sh installs it)" >&2
  exit 1
fi
if [ ! -f "$build/compile_commands.json" ]; then
  echo "check-tidy: $build/compile_commands.json: missing (configure the build first)" >&2
  exit 1
fi
report="$(mktemp)"
trap 'rm -f "$report"' EXIT
# GCC's flags the project builds with, which clang does not know, are not findings.
find strategies trial sweep -name '*.cc' -print0 | sort -z |
  xargs -0 -P 2 -n 1 "$tidy" -p "$build" --quiet --extra-arg=-Wno-unknown-warning-option \
    2>/dev/null | grep -E '^/.*(warning|error):' > "$report" || true
if [ -s "$report" ]; then
  echo "check-tidy: $(wc -l < "$report") findings:" >&2
  cat "$report" >&2
  exit 1
fi
echo "check-tidy: no findings in strategies/, trial/, sweep/"
