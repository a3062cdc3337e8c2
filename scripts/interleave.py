#!/usr/bin/env python3
"""Compares two builds of a Google Benchmark binary on a machine whose speed drifts.

Runs OLD and NEW alternately (OLD first in odd rounds, NEW first in even ones), ROUNDS times each, and
prints per benchmark the median of a counter for each binary and the median of the per-round ratios
OLD / NEW (> 1: NEW is faster), with their range. The per-round ratio cancels most of the drift that
two separate runs would show.

  python3 scripts/interleave.py --filter 'BM_IpoptSeededUpdate/variant:2' --rounds 7 \\
      --counter median_ms old/ocp_bench build/bin/ocp_bench
"""
import argparse
import json
import statistics
import subprocess
import sys


def run(binary, pattern):
    out = subprocess.run([binary, "--benchmark_filter=" + pattern, "--benchmark_format=json"],
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out)["benchmarks"]


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("old")
    p.add_argument("new")
    p.add_argument("--filter", required=True, help="--benchmark_filter of both runs")
    p.add_argument("--rounds", type=int, default=7)
    p.add_argument("--counter", default="median_ms", help="the counter compared (real_time: the benchmark's time)")
    a = p.parse_args()
    values = {}  # name -> {"old": [...], "new": [...]}
    for r in range(a.rounds):
        order = (("old", a.old), ("new", a.new)) if r % 2 == 0 else (("new", a.new), ("old", a.old))
        for tag, binary in order:
            for bm in run(binary, a.filter):
                if a.counter not in bm:
                    sys.exit(f"{bm['name']}: no counter '{a.counter}'")
                values.setdefault(bm["name"], {"old": [], "new": []})[tag].append(bm[a.counter])
        print(f"round {r + 1} of {a.rounds}", file=sys.stderr)
    for name, v in values.items():
        ratios = [o / n for o, n in zip(v["old"], v["new"])]
        print(f"{name}: {a.counter} old {statistics.median(v['old']):.4g}, new {statistics.median(v['new']):.4g}; "
              f"old/new per round: median {statistics.median(ratios):.3f} (from {min(ratios):.3f} to {max(ratios):.3f})")


if __name__ == "__main__":
    main()
