#!/usr/bin/python3
"""Plots the Chung & Ooi (2011) benchmark curves from examples/impact output.

    impact --test 0 --out out/impact && /usr/bin/python3 scripts/dem/plot_chung_ooi.py out/impact

Writes chung_ooi.png next to the CSVs: test 1/2 force-overlap against Hertz, test 3 e_out vs e_in,
tests 4-8 the simulated curve (dots) with the gross-sliding limit of rigid-body impulse theory
(line), which the simulation must meet where the contact slides throughout.
Reference: Chung Y.C., Ooi J.Y. (2011) Granular Matter 13:643-656.
"""
import csv
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def main(folder):
    summary = json.load(open(os.path.join(folder, "summary.json")))
    fig, axes = plt.subplots(3, 3, figsize=(13, 11))
    axes = axes.ravel()
    for t in (1, 2):
        p = os.path.join(folder, f"impact_test{t}.csv")
        if not os.path.exists(p):
            continue
        d = read(p)
        ax = axes[t - 1]
        ax.plot([1e6 * x for x in d["overlap"]], d["force"], ".", ms=2, label="lbdem")
        ax.plot([1e6 * x for x in d["overlap"]], d["force_hertz_of_overlap"], "-", lw=1, label="Hertz")
        ax.set_xlabel("overlap (µm)")
        ax.set_ylabel("normal force (N)")
        ax.set_title(f"test {t}: elastic normal impact")
        ax.legend()
    p = os.path.join(folder, "impact_test3.csv")
    if os.path.exists(p):
        d = read(p)
        ax = axes[2]
        ax.plot(d["e_prescribed"], d["e_alumina"], "o", ms=4, label="Al2O3")
        ax.plot(d["e_prescribed"], d["e_cast_iron"], "x", ms=4, label="cast iron")
        ax.plot([0, 1], [0, 1], "k-", lw=1, label="e_out = e_in")
        ax.set_xlabel("prescribed e_n")
        ax.set_ylabel("rebound e_n")
        ax.set_title("test 3: restitution")
        ax.legend()
    for t in range(4, 9):
        p = os.path.join(folder, f"impact_test{t}.csv")
        if not os.path.exists(p):
            continue
        d = read(p)
        cols = summary.get(f"test{t}", {}).get("columns", "")
        names = dict(part.split(" = ", 1) for part in cols.split("; ") if " = " in part)
        ax = axes[t - 1]
        ax.plot(d["x"], d["y1"], "o", ms=4, label="lbdem: " + names.get("y1", "y1"))
        ax.plot(d["x"], d["y1_sliding_limit"], "-", lw=1, label="gross sliding limit")
        if t in (5, 6, 8):
            ax2 = ax.twinx()
            ax2.plot(d["x"], d["y2"], "s", ms=3, color="C2", label=names.get("y2", "y2"))
            ax2.plot(d["x"], d["y2_sliding_limit"], "--", lw=1, color="C3")
            ax2.set_ylabel(names.get("y2", "y2"))
        ax.set_xlabel(names.get("x", "x"))
        ax.set_ylabel(names.get("y1", "y1"))
        ax.set_title(f"test {t}")
        ax.legend(fontsize=7)
    axes[8].axis("off")
    axes[8].text(0.0, 0.5, json.dumps({k: v for k, v in summary.items() if k in ("test1", "test2", "test3")},
                                      indent=1)[:900], fontsize=6, family="monospace", va="center")
    fig.tight_layout()
    out = os.path.join(folder, "chung_ooi.png")
    fig.savefig(out, dpi=110)
    print("wrote", out)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "impact_out")
