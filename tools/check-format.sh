#!/usr/bin/env bash
# Fails if any tracked C++ file (*.hpp, *.cpp) differs from what clang-format 14 makes of it with
# the repository's .clang-format. Fix with: clang-format-14 -i <file>
set -euo pipefail
cd "$(dirname "$0")/.."
fmt=$(command -v clang-format-14 || command -v clang-format)
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  mapfile -t files < <(git ls-files '*.hpp' '*.cpp')
else
  mapfile -t files < <(find include tests examples benchmarks -name '*.hpp' -o -name '*.cpp' | sort)
fi
"$fmt" --dry-run --Werror "${files[@]}"
echo "clang-format: ${#files[@]} files formatted"
