#!/usr/bin/env bash
# Settling-sphere and array-drag validation study (docs/validation-coupling.md, "Settling against
# ten Cate's measured maximum", "Bounce-back with moving particles", "Drag at the collapse's
# relaxation time").
#
#   scripts/coupling/settling_study.sh SETTLING_SPHERE DRAG_ARRAY [RUN_DIR]
#
# Runs every case of the study one after another (one process at a time, OMP_NUM_THREADS=1) in
# RUN_DIR (default ./settling_study_runs), one folder per run (summary.json, settling_sphere.csv,
# stdout.txt, stderr.txt, time.txt), then prints the tables from the summary.json files.
# A run whose folder already holds a summary.json is not run again, so the queue can be resumed.
# The most important runs come first; the 16 cells/d runs (~16x the cost of 8) come last.
#
# Environment:
#   STUDY_MAX_CPD=12     skip the runs above this resolution (default: 16, all)
#   STUDY_TABLES_ONLY=1  run nothing, print the tables of what RUN_DIR holds
#   STUDY_BUDGET_S=7200  start no run once the queue has spent this many wall seconds (default: none)
set -u
if [ $# -lt 2 ]; then
  echo "usage: $0 SETTLING_SPHERE DRAG_ARRAY [RUN_DIR]" >&2
  exit 2
fi
SS=$(readlink -f "$1")
DA=$(readlink -f "$2")
RUNS=${3:-settling_study_runs}
MAX_CPD=${STUDY_MAX_CPD:-16}
BUDGET=${STUDY_BUDGET_S:-0}
export OMP_NUM_THREADS=1
mkdir -p "$RUNS"
RUNS=$(readlink -f "$RUNS")
LOG=$RUNS/queue.log
START=$(date +%s)

# run ID CELLS_PER_DIAMETER BINARY ARGS...
run() {
  local id=$1 cpd=$2 bin=$3
  shift 3
  local dir=$RUNS/$id
  [ -n "${STUDY_TABLES_ONLY:-}" ] && return 0
  [ -f "$dir/summary.json" ] && return 0
  if [ "$cpd" -gt "$MAX_CPD" ]; then
    echo "$(date -Is) skip $id (cells/d $cpd > STUDY_MAX_CPD $MAX_CPD)" >>"$LOG"
    return 0
  fi
  if [ "$BUDGET" -gt 0 ] && [ $(($(date +%s) - START)) -ge "$BUDGET" ]; then
    echo "$(date -Is) skip $id (budget ${BUDGET} s spent)" >>"$LOG"
    return 0
  fi
  mkdir -p "$dir"
  /usr/bin/time -f "%e %U" -o "$dir/time.txt" "$bin" "$@" --cells-per-diameter "$cpd" \
    --out "$dir" >"$dir/stdout.txt" 2>"$dir/stderr.txt"
  local rc=$?
  echo "$(date -Is) rc=$rc $id $(cat "$dir/time.txt" 2>/dev/null | tail -1)" >>"$LOG"
  echo "$id rc=$rc" >&2
}

# settling sphere: ss ID CASE CPD ARGS...
ss() {
  local id=$1 case=$2 cpd=$3
  shift 3
  run "$id" "$cpd" "$SS" --case "$case" "$@"
}
# the NT PSM: nt CASE CPD U_LATTICE WEIGHTING COLLISION
nt() { ss "nt_$1_n$2_u$3_$4_$5" "$1" "$2" --scheme nt --u-lattice "$3" --weighting "$4" --collision "$5"; }
# the paper's configuration: paper CASE CPD U_LATTICE
paper() { ss "paper_$1_n$2_u$3" "$1" "$2" --scheme paper --u-lattice "$3"; }
# bounce-back (Wen's force), every step in the CSV: bb CASE CPD U_LATTICE COLLISION
bb() { ss "bb_$1_n$2_u$3_$4" "$1" "$2" --scheme bb --u-lattice "$3" --collision "$4" --output-every 1 \
  --allow-unstable-coupling; }
# array drag: da SCHEME WEIGHTING CPD TAU
da() { run "da_$1_$2_n$3_t$4" "$3" "$DA" --phi 0.125 --scheme "$1" --weighting "$2" --tau "$4"; }

CASES="E4 E3 E2 E1"

# 1. cheap: array drag (Zick & Homsy), at tau = 1 and at the settling runs' lowest tau
for n in 8 12 16; do
  da paper tau $n 1; da nt linear $n 1; da nt tau $n 1; da bb linear $n 1
done
for t in 0.53 0.58; do
  da paper tau 8 $t; da nt linear 8 $t; da nt tau 8 $t; da bb linear 8 $t
done
# 2. 8 cells/d: NT (tau through u_lattice, weighting, collision), bounce-back, paper
for c in $CASES; do
  for w in linear tau; do
    for u in 0.04 0.02 0.08; do nt $c 8 $u $w bgk; done
  done
done
for c in E4 E3; do
  for u in 0.02 0.04; do
    for col in trt mrt; do nt $c 8 $u linear $col; done
  done
done
for c in E4 E3; do
  for u in 0.04 0.02 0.08 0.1; do
    for col in bgk trt mrt; do bb $c 8 $u $col; done
  done
done
for c in E4 E3 E2; do paper $c 8 0.04; done
# E1 at u_lattice 0.04 is refused: dt = 1.97 ms exceeds the DEM's stable step (1.61 ms) and the
# paper's step order takes one DEM step per fluid step
paper E1 8 0.03
# bounce-back: the tau threshold at 8 cells/d (BGK and MRT; TRT diverges within 100 steps there)
for c in E4 E3; do
  for u in 0.05 0.06 0.07; do
    for col in bgk mrt; do bb $c 8 $u $col; done
  done
done
for col in bgk mrt; do bb E3 8 0.03 $col; done
# array drag at the tau of the settling runs (E2, E1 at 8 cells/d; E4 at 12, 16 cells/d)
for t in 0.73 1.15; do
  da paper tau 8 $t; da nt linear 8 $t; da nt tau 8 $t; da bb linear 8 $t
done
for n in 12 16; do
  da paper tau $n 0.53; da nt linear $n 0.53; da nt tau $n 0.53; da bb linear $n 0.53
done
# NT at 12 cells/d with the tau of 8 cells/d (u_lattice 0.04 x 8/12): resolution at fixed tau
for c in E4 E3; do
  for w in linear tau; do nt $c 12 0.026667 $w bgk; done
done
# 3. 12 cells/d
for c in $CASES; do
  for w in linear tau; do nt $c 12 0.04 $w bgk; done
done
for c in E4 E3; do
  for u in 0.04 0.08; do
    for col in bgk trt mrt; do bb $c 12 $u $col; done
  done
done
for col in bgk mrt; do bb E4 12 0.06 $col; bb E3 12 0.02 $col; done
# 4. 16 cells/d (E3, E4 first), the paper at 12
for c in E4 E3; do nt $c 16 0.04 linear bgk; done
for c in E4 E3; do paper $c 12 0.04; done
for c in E4 E3; do
  for col in bgk trt mrt; do bb $c 16 0.04 $col; done
done
for c in E4 E3; do nt $c 16 0.04 tau bgk; done
for c in E2 E1; do
  for w in linear tau; do nt $c 16 0.04 $w bgk; done
done

# tables
/usr/bin/env python3 - "$RUNS" <<'EOF'
import json, os, re, sys

runs = sys.argv[1]
R = {}
for d in sorted(os.listdir(runs)):
    p = os.path.join(runs, d)
    s = os.path.join(p, "summary.json")
    if not os.path.isfile(s):
        continue
    j = json.load(open(s))
    j["_dir"] = p
    try:
        j["_cpu"] = float(open(os.path.join(p, "time.txt")).read().split()[-1])
    except Exception:
        j["_cpu"] = float("nan")
    R[d] = j


def pct(x):
    return "—" if x is None else f"{100 * x:+.1f}"


def cells(j):
    c = j["cells"]
    return int(c["x"] * c["y"] * c["z"])


def ulat(j):
    return j["u_inf_unbounded_m_s"] * j["dt_s"] / j["dx_m"]


def outcome(j):
    if j.get("completed", j.get("stable", True)):
        return "ran"
    f = j.get("failure", "")
    m = re.search(r"step (\d+)", f)
    step = m.group(1) if m else "?"
    kind = "particle speed" if "particle" in f else ("lattice speed" if "lattice speed" in f else "monitor")
    return f"diverged, step {step} ({kind})"


def err(j):
    # a stopped run has no result; the older driver still wrote u_max_m_s, the newer
    # u_max_before_stop_m_s: both are shown in brackets
    e = j.get("u_max_error_vs_measured")
    if j.get("completed", True):
        return pct(e)
    u = j.get("u_max_before_stop_m_s", j.get("u_max_m_s"))
    if u is None:
        return "—"
    return f"({100 * (u / j['u_max_measured_m_s'] - 1):+.1f})"


def row(cols):
    print("| " + " | ".join(str(c) for c in cols) + " |")


def table(title, head, rows):
    print(f"\n### {title}\n")
    row(head)
    row(["---"] * len(head))
    for r in rows:
        row(r)


order = {"E1": 1, "E2": 2, "E3": 3, "E4": 4}


def ss_runs(pred):
    v = [j for k, j in R.items() if j.get("geometry") == "box" and pred(k, j)]
    return sorted(v, key=lambda j: (order[j["case"]], j["cells_per_diameter"], ulat(j), j.get("weighting", ""), j.get("collision", "")))


def cost(j):
    return [f"{cells(j):,}", int(j["steps"]), f"{j['wall_s']:.0f}", f"{j['_cpu']:.0f}"]


H = ["case", "cells/d", "u_lattice", "τ"]
C = ["cells", "steps", "wall s", "cpu s"]

table("NT PSM, resolution and weighting (u_lattice 0.04, BGK); error of u_max against the measured maximum, %",
      H + ["weighting", "error %", "outcome"] + C,
      [[j["case"], int(j["cells_per_diameter"]), f"{ulat(j):.2f}", f"{j['tau']:.3f}", j["weighting"], err(j), outcome(j)] + cost(j)
       for j in ss_runs(lambda k, j: k.startswith("nt_") and abs(ulat(j) - 0.04) < 1e-6 and j["collision"] == "bgk")])
table("NT PSM, τ through u_lattice at 8 cells/d (BGK)",
      H + ["weighting", "error %", "outcome"] + C,
      [[j["case"], int(j["cells_per_diameter"]), f"{ulat(j):.2f}", f"{j['tau']:.3f}", j["weighting"], err(j), outcome(j)] + cost(j)
       for j in ss_runs(lambda k, j: k.startswith("nt_") and j["cells_per_diameter"] == 8 and j["collision"] == "bgk")])
table("NT PSM, resolution at the τ of 8 cells/d (u_lattice 0.04 × 8 / cells per diameter, BGK)",
      H + ["weighting", "error %", "outcome"] + C,
      [[j["case"], int(j["cells_per_diameter"]), f"{ulat(j):.3f}", f"{j['tau']:.3f}", j["weighting"], err(j), outcome(j)] + cost(j)
       for j in ss_runs(lambda k, j: k.startswith("nt_") and abs(ulat(j) * j["cells_per_diameter"] / 8 - 0.04) < 1e-4 and j["collision"] == "bgk")])
table("NT PSM, collision operator at the lowest τ (8 cells/d, B = ε)",
      H + ["collision", "error %", "outcome"] + C,
      [[j["case"], int(j["cells_per_diameter"]), f"{ulat(j):.2f}", f"{j['tau']:.3f}", j["collision"], err(j), outcome(j)] + cost(j)
       for j in ss_runs(lambda k, j: k.startswith("nt_") and j["cells_per_diameter"] == 8 and j["weighting"] == "linear"
                        and j["case"] in ("E3", "E4") and ulat(j) < 0.05)])
table("The paper's configuration (edge-length coverage, MechSys operator, limiter, one DEM step per LBM step)",
      H + ["error %", "outcome", "limited cell-steps"] + C,
      [[j["case"], int(j["cells_per_diameter"]), f"{ulat(j):.2f}", f"{j['tau']:.3f}", err(j), outcome(j),
        (f"{j['limiter']['limited_fraction']:.1e}" if "limiter" in j else "—")] + cost(j)
       for j in ss_runs(lambda k, j: k.startswith("paper_"))])


def bb_extra(j):
    # the gap (in cells) at the last CSV row, at the last monitor check passed, at the first
    # speed warning; the fluid lattice speed of the failure
    dx = j["dx_m"]
    rows = []
    with open(os.path.join(j["_dir"], "settling_sphere.csv")) as f:
        next(f)
        for line in f:
            rows.append([float(x) for x in line.split(",")])
    dt = j["dt_s"]
    step = lambda r: int(round(r[0] / dt))
    by_step = {step(r): r for r in rows}
    last = rows[-1]
    g_last = last[2] / dx
    err_txt = open(os.path.join(j["_dir"], "stderr.txt")).read()
    w = re.search(r"lattice speed ([0-9.]+) at cell \((\d+), (\d+), (\d+)\) exceeds 0.1 at step (\d+)", err_txt)
    g_warn = "—"
    if w:
        s = int(w.group(5))
        r = by_step.get(s) or min(rows, key=lambda r: abs(step(r) - s))
        g_warn = f"{r[2] / dx:.2f} (step {s})"
    g_pass = "—"
    f = j.get("failure", "")
    m = re.search(r"run stopped at step (\d+)", f)
    if m:
        s = int(m.group(1)) - 100
        r = min(rows, key=lambda r: abs(step(r) - s))
        g_pass = f"{r[2] / dx:.2f}"
    # the first step whose particle speed departs from the mean of its neighbours by > 10 % of
    # the record's maximum (the period-2 oscillation that precedes a divergence)
    umax = max(r[3] for r in rows)
    g_osc = "—"
    for i in range(1, len(rows) - 1):
        if step(rows[i + 1]) - step(rows[i - 1]) == 2 and abs(rows[i][3] - 0.5 * (rows[i - 1][3] + rows[i + 1][3])) > 0.1 * umax:
            g_osc = f"{rows[i][2] / dx:.2f} (step {step(rows[i])})"
            break
    u = re.search(r"\|u\| = ([0-9.]+)", f) or re.search(r"particle lattice speed ([0-9.]+)", f)
    return f"{g_last:.2f}", g_pass, g_warn, g_osc, (f"{float(u.group(1)):.2f}" if u else "—")


def re_cell(j):
    nu = (j["tau"] - 0.5) / 3
    return ulat(j) / nu


bbr = ss_runs(lambda k, j: k.startswith("bb_"))
table("Bounce-back (Wen's force): where it runs and where it diverges",
      H + ["Re_cell = u_lat/ν_lat", "collision", "outcome", "error %", "gap at end (cells)", "gap at last check passed", "gap at first fluid u > 0.1", "gap at step-to-step jump > 10 % u_max", "fluid speed at stop"] + C,
      [[j["case"], int(j["cells_per_diameter"]), f"{ulat(j):.2f}", f"{j['tau']:.3f}", f"{re_cell(j):.2f}", j["collision"], outcome(j), err(j)]
       + list(bb_extra(j)) + cost(j) for j in sorted(bbr, key=lambda j: (order[j["case"]], j["cells_per_diameter"], ulat(j), ["bgk", "trt", "mrt"].index(j["collision"])))])

da = sorted([j for j in R.values() if j.get("case") == "drag_array"],
            key=lambda j: (j["tau"], j["scheme"], j["weighting"], j["cells_per_diameter_actual"]))
lab = lambda j: "paper" if j["scheme"] == "paper" else ("bounce-back" if j["scheme"] == "bb" else f"NT, {'B = ε' if j['weighting'] == 'linear' else 'B(ε,τ)'}")
table("Drag, simple cubic array φ = 0.125 (Zick & Homsy 1982, K = 4.292)",
      ["scheme", "τ", "cells/d (L)", "K", "error %", "steps", "converged", "wall s"],
      [[lab(j), f"{j['tau']:g}", f"{j['cells_per_diameter_actual']:.1f} ({int(j['cells'])})", f"{j['K']:.3f}", pct(j["relative_error"]),
        int(j["steps"]), j["converged"], f"{j['wall_s']:.1f}"] for j in da])
tot = sum(j["wall_s"] for j in R.values())
print(f"\n{len(R)} runs, {tot:.0f} wall s in all ({sum(j['_cpu'] for j in R.values()):.0f} cpu s)")
EOF
