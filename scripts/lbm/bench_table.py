#!/usr/bin/env python3
"""Turns lbm_bench's JSON output into the Markdown table of docs/performance-lbm.md.

usage: build/gcc/benchmarks/lbm/lbm_bench --benchmark_format=json > bench.json
       scripts/lbm/bench_table.py bench.json
"""
import json
import sys


def main(path):
    d = json.load(open(path))
    ctx = d["context"]
    print(f"host {ctx.get('host_name', '?')}, {ctx.get('num_cpus', '?')} CPUs at "
          f"{ctx.get('mhz_per_cpu', '?')} MHz; load at start {ctx.get('loadavg_start', '?')}; "
          f"triad {ctx.get('triad_GBps_1thread', '?')} GB/s (1 thread), "
          f"{ctx.get('triad_GBps_2thread', '?')} GB/s (2 threads)\n")
    print("| lattice | collision | streaming | real | threads | MLUPS | GB/s | triad GB/s | roofline |")
    print("|---|---|---|---|---|---|---|---|---|")
    for b in d["benchmarks"]:
        name = b["name"].split("/")
        lat, op, pat, real = name[:4]
        print(f"| {lat} | {op} | {pat} | {real} | {int(b['threads'])} | {b['MLUPS']:.1f} | "
              f"{b['GBps']:.1f} | {b.get('triad_GBps', float('nan')):.1f} | "
              f"{100 * b['roofline']:.0f} % |")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
