#!/usr/bin/env bash
# Same-job A/B of two bench_dem binaries (e.g. before and after a change), alternated REPS times
# over every case (or the cases matching FILTER); prints each case's particle-steps/s for both
# and their ratio B/A within the repetition, then the median and range of the ratios. The
# machine is shared: compare only within a repetition.
# usage: benchmarks/dem/ab_binaries.sh BENCH_DEM_A BENCH_DEM_B [REPS] [FILTER]
set -euo pipefail
a="$1"; b="$2"; reps="${3:-5}"; filter="${4:-.}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
for rep in $(seq "$reps"); do
  for side in a b; do
    bin="$a"; [[ "$side" == b ]] && bin="$b"
    "$bin" --benchmark_filter="$filter" --benchmark_format=json >"$work/$side.$rep.json" 2>/dev/null
  done
  echo "$rep $(cut -d' ' -f1 /proc/loadavg)" >>"$work/loads"
done
python3 - "$work" "$reps" <<'PY'
import json, statistics, sys
work, reps = sys.argv[1], int(sys.argv[2])
loads = dict(line.split() for line in open(f"{work}/loads"))
ratios = {}
for rep in range(1, reps + 1):
    runs = {s: {x["name"]: x["particle_steps_per_s"]
                for x in json.load(open(f"{work}/{s}.{rep}.json"))["benchmarks"]} for s in "ab"}
    for name, va in runs["a"].items():
        vb = runs["b"][name]
        ratios.setdefault(name, []).append(vb / va)
        print(f"rep {rep} load {loads[str(rep)]} {name}: A {va:.3e} B {vb:.3e} B/A {vb / va:.3f}")
for name, r in ratios.items():
    print(f"{name}: B/A median {statistics.median(r):.3f}, range {min(r):.3f}-{max(r):.3f} "
          f"({len(r)} repetitions)")
PY
