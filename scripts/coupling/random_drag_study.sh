#!/usr/bin/env bash
# Drag of fixed random arrays of spheres against van der Hoef, Beetstra & Kuipers 2005 (J. Fluid
# Mech. 528:233, eq. 42: F = 10 phi/(1-phi)^2 + (1-phi)^2 (1 + 1.5 sqrt(phi)), their LBM data
# within +-3 % of it for phi <= 0.6), at the collapse's relaxation time (tau = 0.556) for each
# coupling scheme and resolution (docs/validation-coupling.md, "Drag of random packings").
#
#   scripts/coupling/random_drag_study.sh DRAG_ARRAY [RUN_DIR]
#
# Steady to 1e-6 per 100 steps within 30,000 steps. One process at a time (OMP_NUM_THREADS=1),
# one folder per run in RUN_DIR (default
# ./random_drag_runs); a folder that holds a summary.json is not run again. Prints the table of
# the mean relative error over the seeds (and its spread) per scheme, phi and cells/d.
# Environment: STUDY_TABLES_ONLY=1 prints the table only; STUDY_BUDGET_S=N starts no run after
# N wall seconds; STUDY_MAX_CPD=N skips the resolutions above N; STUDY_CPDS="7" and
# STUDY_SEEDS="3 4 5" set the resolutions and packings run (default "5 7 10 14" and "1 2").
set -u
if [ $# -lt 1 ]; then
  echo "usage: $0 DRAG_ARRAY [RUN_DIR]" >&2
  exit 2
fi
DA=$(readlink -f "$1")
RUNS=${2:-random_drag_runs}
BUDGET=${STUDY_BUDGET_S:-0}
MAX_CPD=${STUDY_MAX_CPD:-16}
export OMP_NUM_THREADS=1
mkdir -p "$RUNS"
RUNS=$(readlink -f "$RUNS")
START=$(date +%s)

# run SCHEME WEIGHTING PHI CPD SEED
run() {
  local dir=$RUNS/$1_$2_phi$3_n$4_s$5
  [ -n "${STUDY_TABLES_ONLY:-}" ] && return 0
  [ -f "$dir/summary.json" ] && return 0
  [ "$4" -gt "$MAX_CPD" ] && return 0
  if [ "$BUDGET" -gt 0 ] && [ $(($(date +%s) - START)) -ge "$BUDGET" ]; then return 0; fi
  mkdir -p "$dir"
  /usr/bin/time -f "%e %U" -o "$dir/time.txt" "$DA" --packing random --spheres 54 --seed "$5" \
    --phi "$3" --cells-per-diameter "$4" --tau 0.556 --u 5e-4 --scheme "$1" --weighting "$2" \
    --max-steps 30000 --tolerance 1e-6 --out "$dir" >"$dir/stdout.txt" 2>"$dir/stderr.txt"
  echo "$(basename "$dir") rc=$? $(tail -1 "$dir/time.txt")" >&2
}

for n in ${STUDY_CPDS:-5 7 10 14}; do
  for phi in 0.6 0.55 0.5; do
    for seed in ${STUDY_SEEDS:-1 2}; do
      run paper tau $phi $n $seed
      run nt linear $phi $n $seed
      run nt tau $phi $n $seed
      run bb linear $phi $n $seed
    done
  done
done

/usr/bin/env python3 - "$RUNS" <<'EOF'
import json, os, sys
from collections import defaultdict

runs = sys.argv[1]
groups = defaultdict(list)
for d in sorted(os.listdir(runs)):
    s = os.path.join(runs, d, "summary.json")
    if not os.path.isfile(s):
        continue
    j = json.load(open(s))
    if "relative_error" not in j:
        continue
    try:
        cpu = float(open(os.path.join(runs, d, "time.txt")).read().split()[-1])
    except Exception:
        cpu = float("nan")
    key = (j["scheme"], j["weighting"], j["phi"], round(j["cells_per_diameter_actual"]))
    groups[key].append((j["relative_error"], j["converged"], j["steps"], cpu, j["cells"]))
print("| scheme | weighting | phi | 2a/dx | seeds | F error (mean) | spread | steps | cells | CPU s |")
print("|---|---|---|---|---|---|---|---|---|---|")
for (sch, w, phi, n), v in sorted(groups.items(), key=lambda kv: (kv[0][2], kv[0][0], kv[0][1], kv[0][3])):
    e = [x[0] for x in v]
    mean = sum(e) / len(e)
    conv = "" if all(x[1] for x in v) else " (not converged)"
    print(f"| {sch} | {w} | {phi} | {n} | {len(v)} | {100 * mean:+.1f} %{conv} | "
          f"{100 * (max(e) - min(e)):.1f} | {int(sum(x[2] for x in v) / len(v))} | "
          f"{int(v[0][4]) ** 3} | {sum(x[3] for x in v) / len(v):.0f} |")
EOF
