#!/usr/bin/env bash
# Checks that every C++ file of the project is as clang-format (.clang-format: Google-based, 100
# columns) writes it; names the files that are not. Fix them with:
#   git ls-files '*.cc' '*.h' | xargs clang-format -i
set -euo pipefail
cd "$(dirname "$0")/.."
format="$(command -v clang-format || command -v clang-format-14 || true)"
if [ -z "$format" ]; then
  echo "check-format: clang-format is not installed (scripts/install-deps.sh installs it)" >&2
  exit 1
fi
bad=()
while IFS= read -r -d '' file; do
  "$format" --dry-run -Werror "$file" > /dev/null 2>&1 || bad+=("$file")
done < <(find apps bench core fixtures planning render rules scoring sim strategies sweep tests trial view \
           \( -name '*.cc' -o -name '*.h' \) -print0 | sort -z)
if [ ${#bad[@]} -gt 0 ]; then
  echo "check-format: ${#bad[@]} files are not clang-formatted:" >&2
  printf '  %s\n' "${bad[@]}" >&2
  exit 1
fi
echo "check-format: every file is formatted"
