#!/usr/bin/env python3
"""Plots the cavity driver's centreline profiles against Ghia, Ghia & Shin 1982.

usage: scripts/lbm/plot_cavity.py OUT_DIR [RE] [--png FILE]
OUT_DIR is the --out folder of examples/cavity (centreline_u.csv, centreline_v.csv); RE (100 or
400) selects tests/data/ghia_re{RE}_{u,v}.csv. Needs matplotlib.
"""
import csv
import pathlib
import sys


def read(path):
    rows = [r for r in csv.reader(open(path)) if r and not r[0].startswith("#")]
    return [[float(v) for v in r[:2]] for r in rows[1:]]


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    out = pathlib.Path(argv[1])
    re = argv[2] if len(argv) > 2 and not argv[2].startswith("--") else "100"
    png = argv[argv.index("--png") + 1] if "--png" in argv else str(out / "centrelines.png")
    data = pathlib.Path(__file__).resolve().parents[2] / "tests" / "data"
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(1, 2, figsize=(9, 4))
    u, v = read(out / "centreline_u.csv"), read(out / "centreline_v.csv")
    gu, gv = read(data / f"ghia_re{re}_u.csv"), read(data / f"ghia_re{re}_v.csv")
    ax[0].plot([r[1] for r in u], [r[0] for r in u], label="lbdem")
    ax[0].plot([r[1] for r in gu], [r[0] for r in gu], "o", mfc="none", label="Ghia 1982")
    ax[0].set(xlabel="u/U on x = 1/2", ylabel="y/L")
    ax[1].plot([r[0] for r in v], [r[1] for r in v], label="lbdem")
    ax[1].plot([r[0] for r in gv], [r[1] for r in gv], "o", mfc="none", label="Ghia 1982")
    ax[1].set(xlabel="x/L", ylabel="v/U on y = 1/2")
    for a in ax:
        a.legend()
        a.grid(alpha=0.3)
    fig.suptitle(f"lid-driven cavity, Re = {re}")
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    print("wrote", png)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
