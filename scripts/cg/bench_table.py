#!/usr/bin/env python3
"""Turns bench_cg's JSON output into the tables of docs/performance-cg.md.

    ./build/gcc/benchmarks/cg/bench_cg --benchmark_out=cg.json --benchmark_out_format=json
    python3 scripts/cg/bench_table.py cg.json

Per kernel and size: wall and CPU time per particle without contacts, and the extra time per
contact (the run with contacts minus the run without, divided by the contact count), for 1 and
2 threads. Standard library only.
"""
import json
import sys
from collections import defaultdict


def main(path):
    runs = json.load(open(path))
    ctx = runs.get("context", {})
    print("load average during the run:", ctx.get("load_avg"), " CPUs:", ctx.get("num_cpus"))
    t = defaultdict(dict)
    for b in runs["benchmarks"]:
        name, n, threads, with_c = b["name"].split("/")[:4]
        unit = {"ms": 1e-3, "us": 1e-6, "ns": 1e-9, "s": 1.0}[b["time_unit"]]
        t[(name, int(n), int(threads))][int(with_c)] = (
            b["real_time"] * unit, b["cpu_time"] * unit, b["particles"], b["contacts"], b["rves"])
    print("| kernel | particles | RVEs | threads | ns/particle wall (cpu) | ns/contact wall (cpu) |")
    print("|---|---|---|---|---|---|")
    for (name, n, threads), v in sorted(t.items()):
        if 0 not in v or 1 not in v:
            continue
        w0, c0, np_, _, rves = v[0]
        w1, c1, _, nc, _ = v[1]
        print("| %s | %.0e | %d | %d | %.0f (%.0f) | %.0f (%.0f) |" % (
            name, np_, rves, threads, 1e9 * w0 / np_, 1e9 * c0 / np_,
            1e9 * (w1 - w0) / nc, 1e9 * (c1 - c0) / nc))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "cg.json")
