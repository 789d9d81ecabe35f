#!/usr/bin/python3
"""Bar chart of the settling-bed throughput: lbdem against LIGGGHTS and LAMMPS from one job of
benchmarks/peers/run_peers.sh.

    RANKS="1 2" REPS=3 benchmarks/peers/run_peers.sh build/gcc/benchmarks/dem/bench_dem
    /usr/bin/python3 scripts/dem/plot_bench.py build/peers docs/figures/dem-bench.png
"""
import csv
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(folder, out):
    rows = list(csv.DictReader(open(os.path.join(folder, "peers.csv"))))
    bars = {}
    for r in rows:
        if r["unit"] != "particle-steps/s":
            continue
        bars.setdefault((r["code"], int(r["ranks"])), []).append(float(r["value"]))
    ours = os.path.join(folder, "run", "ours_bench_dem.json")
    if os.path.exists(ours):
        for b in json.load(open(ours))["benchmarks"]:
            label = "lbdem 24k" if b["particles"] < 5e4 else "lbdem 100k"
            bars.setdefault((label, int(b["threads"])), []).append(b["particle_steps_per_s"])
    codes = sorted({c for c, _ in bars}, key=lambda c: (not c.startswith("lbdem"), c))
    fig, ax = plt.subplots(figsize=(7, 4))
    w = 0.38
    for k, ranks in enumerate((1, 2)):
        vals = [max(bars.get((c, ranks), [0])) for c in codes]
        ax.bar([i + (k - 0.5) * w for i in range(len(codes))], [v / 1e6 for v in vals], w,
               label=f"{ranks} core(s)")
    ax.set_xticks(range(len(codes)))
    ax.set_xticklabels(codes)
    ax.set_ylabel("million particle-steps / s (best run)")
    ax.set_title("settling bed, same job (shared 2-core machine)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)
    print("wrote", out)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
