#!/usr/bin/env bash
# clang++'s front end (-fsyntax-only: every template instantiated, every warning an error) on the
# translation units of a configured build that a second, built configuration leaves out.
# tools/test.sh builds its sanitizer pass without the drivers, benchmarks and validations (their
# instrumented -O1 code generation took 1-3 min a file, and that pass does not run them); this
# keeps them warning-clean under clang++ at a few seconds a file.
#   bash tools/clang-syntax.sh <configured dir> [<built dir>]
# Both need -DCMAKE_EXPORT_COMPILE_COMMANDS=ON; without <built dir> every unit is checked.
set -euo pipefail
cd "$(dirname "$0")/.."
full=${1:?usage: clang-syntax.sh <configured dir> [<built dir>]}
built=${2:-}
[ -f "$full/compile_commands.json" ] || { echo "clang-syntax: no $full/compile_commands.json" >&2; exit 1; }
[ -z "$built" ] || [ -f "$built/compile_commands.json" ] ||
  { echo "clang-syntax: no $built/compile_commands.json" >&2; exit 1; }
python3 - "$full/compile_commands.json" "${built:+$built/compile_commands.json}" "$(nproc)" <<'EOF'
import concurrent.futures, json, os, shlex, subprocess, sys

full, built, jobs = sys.argv[1], sys.argv[2], int(sys.argv[3])


def key(database, entry):  # sources generated in a build tree are the same unit in both trees
    root = os.path.dirname(os.path.abspath(database)) + os.sep
    f = entry["file"]
    return "<build>/" + f[len(root):] if f.startswith(root) else f


done = {key(built, e) for e in json.load(open(built))} if built else set()
units = [e for e in json.load(open(full)) if key(full, e) not in done]


def syntax_only(entry):
    args = shlex.split(entry["command"])
    out, skip = [], False
    for a in args:
        if skip:
            skip = False
        elif a in ("-o", "-MF", "-MT", "-MQ"):
            skip = True
        elif a not in ("-c", "-MD", "-MMD"):
            out.append(a)
    p = subprocess.run(out + ["-fsyntax-only"], cwd=entry["directory"], capture_output=True,
                       text=True)
    return entry["file"], p.returncode, p.stdout + p.stderr


failed = 0
with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
    for name, rc, text in pool.map(syntax_only, units):
        if rc or text.strip():
            failed += 1
            print(f"clang-syntax: {name}:\n{text}", file=sys.stderr)
if failed:
    sys.exit(f"clang-syntax: {failed} of {len(units)} units have findings (above)")
print(f"clang-syntax: {len(units)} units clean (syntax only; the others were built)")
EOF
