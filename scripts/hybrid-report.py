#!/usr/bin/env python3
"""The hybrid against its fallback on a push sweep (experiments/configs/sweeps/hybrid-push*.yaml).

Reads SWEEP_DIR/results.csv and each run's mpc.csv. Arms are the sweep's `mpc` cases (column case_mpc)
or, without them, its solvers; the reference is the arm whose solver is ddp. Per arm: the cells it falls
in, those where it falls and the reference does not ("worse") and the reverse ("better"). Per Ipopt arm,
over the updates strictly after each push: the share planned by Ipopt within the budget (primary ok and
not late) in the half trot period (0.24 s) after it, with a 95 % interval from resampling the cells
(2 000 resamples, seed 1), and over the whole rest of the run; the primary's iterations in the window
(median, p99; 20 is the budget); per push the iterations Ipopt spends until its first plan within the
budget ("to recover", summed over the updates; median, p99; pushes with none counted apart); the
window's share by impulse and by direction.

Writes SWEEP_DIR/hybrid_report.md and SWEEP_DIR/hybrid_cells.csv (one row per cell and arm), and prints
the report. Usage: hybrid-report.py SWEEP_DIR
"""
import csv
import os
import random
import re
import statistics
import sys

WINDOW_S = 0.24  # half the 0.48 s trot period


def percentile(values, q):
    values = sorted(values)
    return values[min(len(values) - 1, int(q * (len(values) - 1) + 0.5))] if values else float("nan")


def push_time(run):
    match = re.search(r"time: ([0-9.eE+-]+)", run["sim.pushes"])
    if not match:
        raise SystemExit(f"{run['id']}: no push in sim.pushes ({run['sim.pushes']!r})")
    return float(match.group(1))


def main(root):
    path = os.path.join(root, "results.csv")
    if not os.path.exists(path):
        raise SystemExit(f"hybrid-report: {path} does not exist (run the sweep first)")
    runs = list(csv.DictReader(open(path)))
    arm_of = (lambda r: r["case_mpc"]) if runs and "case_mpc" in runs[0] else (lambda r: r["solver"])
    arms = {}
    for r in runs:
        arms.setdefault(arm_of(r), {})[r["case_push"]] = r
    references = [a for a, cells in arms.items() if all(c["solver"] == "ddp" for c in cells.values())]
    if len(references) != 1:
        raise SystemExit(f"hybrid-report: expected one DDP arm, found {references}")
    reference = arms[references[0]]
    lines = ["| arm | fell | worse than DDP | better | 0.24 s after a push: planned within budget (95 % interval) | rest of the run after it | primary iterations in the window, median / p99 | to recover, median / p99 (never) |",
             "|---|---|---|---|---|---|---|---|"]
    splits = []
    cells_out = []
    for arm, cells in arms.items():
        fell = [k for k, c in cells.items() if c["fell"] == "true"]
        worse = sorted(k for k in fell if reference[k]["fell"] != "true")
        better = sorted(k for k, c in cells.items() if c["fell"] != "true" and reference[k]["fell"] == "true")
        per_cell, after, iterations, recover, never = [], [0, 0], [], [], 0
        by = {}
        for key, c in cells.items():
            cells_out.append({"arm": arm, "cell": key, "fell": c["fell"], "reference_fell": reference[key]["fell"],
                              "damping_reason": c["damping_reason"]})
            if c["solver"] != "ipopt":
                continue
            tp, spent, recovered, n, k = push_time(c), 0, False, 0, 0
            for u in csv.DictReader(open(os.path.join(root, c["id"], "mpc.csv"))):
                t = float(u["t"])
                if t <= tp + 1e-9:  # (an update at the push's own tick was measured before it)
                    continue
                good = u["primary_ok"] == "1" and u["late"] == "0"
                after[0] += good
                after[1] += 1
                if not recovered:
                    spent += int(u["primary_iterations"])
                    if good:
                        recover.append(spent)
                        recovered = True
                if t <= tp + WINDOW_S + 1e-9:
                    n += 1
                    k += good
                    iterations.append(int(u["primary_iterations"]))
            never += not recovered
            per_cell.append((k, n))
            impulse = re.search(r"impulse: \[([^]]*)\]", c["sim.pushes"]).group(1).split(",")
            direction = "lateral" if abs(float(impulse[1])) > 0 else "forward"
            size = max(abs(float(v)) for v in impulse)
            for group in (f"{size:g} N s", direction):
                g = by.setdefault(group, [0, 0])
                g[0] += k
                g[1] += n
        if per_cell:
            within, window = sum(k for k, _ in per_cell), sum(n for _, n in per_cell)
            rng = random.Random(1)
            shares = []
            for _ in range(2000):
                sample = [per_cell[rng.randrange(len(per_cell))] for _ in per_cell]
                shares.append(100.0 * sum(k for k, _ in sample) / max(1, sum(n for _, n in sample)))
            shares.sort()
            share = (f"{within} / {window} = {100.0 * within / window:.1f} % "
                     f"({shares[int(0.025 * len(shares))]:.1f}–{shares[int(0.975 * len(shares)) - 1]:.1f})")
            rest = f"{100.0 * after[0] / after[1]:.1f} %"
            splits.append(f"- {arm}, the window by impulse and direction: " + ", ".join(
                f"{g} {100.0 * v[0] / v[1]:.1f} %" for g, v in sorted(by.items()) if v[1]))
        else:
            share = rest = ""
        its = f"{statistics.median(iterations):g} / {percentile(iterations, 0.99):g}" if iterations else ""
        rec = f"{statistics.median(recover):g} / {percentile(recover, 0.99):g} ({never})" if per_cell else ""
        lines.append(f"| {arm} | {len(fell)} / {len(cells)} | {len(worse)} | {len(better)} | {share} | {rest} | {its} | {rec} |")
        for k in worse:
            lines.append(f"| | worse: {k} ({cells[k]['damping_reason']}) | | | | | | |")
    lines += [""] + splits
    report = "\n".join(lines) + "\n"
    with open(os.path.join(root, "hybrid_report.md"), "w") as f:
        f.write(report)
    with open(os.path.join(root, "hybrid_cells.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(cells_out[0].keys()))
        w.writeheader()
        w.writerows(cells_out)
    print(report, end="")
    print(f"wrote {root}/: hybrid_report.md, hybrid_cells.csv")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        raise SystemExit(__doc__.strip().splitlines()[-1])
    main(sys.argv[1])
