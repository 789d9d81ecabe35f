#!/usr/bin/env bash
# clang-tidy 14 with the repository's .clang-tidy (warnings are errors) on the reader harnesses
# of tests/fuzz, through the compile database of a build configured with
# -DLBDEM_BUILD_FUZZERS=ON -DCMAKE_EXPORT_COMPILE_COMMANDS=ON (tools/test.sh's build/clang).
#   bash tools/tidy.sh [build dir, default build/clang] [files..., default tests/fuzz/fuzz_*.cpp]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/clang}
shift || true
files=("$@")
((${#files[@]})) || files=(tests/fuzz/fuzz_*.cpp)
tidy=$(command -v clang-tidy-14 || command -v clang-tidy)
[ -f "$build/compile_commands.json" ] || { echo "tidy: no $build/compile_commands.json" >&2; exit 1; }
rc=0
out=$(printf '%s\n' "${files[@]}" | xargs -P "$(nproc)" -n 1 "$tidy" -p "$build" --quiet 2>&1) || rc=$?
grep -v -E '^[0-9]+ warnings? (and [0-9]+ errors? )?generated\.$' <<<"$out" || true
if ((rc)); then echo "clang-tidy: findings above (the checks and why: .clang-tidy)" >&2; exit 1; fi
echo "clang-tidy: ${#files[@]} files clean"
