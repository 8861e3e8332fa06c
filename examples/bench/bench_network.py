#!/usr/bin/env python3
"""Benchmark (a report, not a test): the contact solver on the Table 2 agglomerate
(examples/agglomerate, St_def = 0.18, seed 20011, 10 strain units, one core), with the
binder network answered as a whole (pair_style hard/overlap network whole, the default)
against the layer-by-layer cascade (network layers), at the deck's budget of 10,000
iterations per step and at the old budget of 1,000, in the same invocation.

  python3 examples/bench/bench_network.py [--repeats 3] [--strain 10] [--write-doc doc/performance.md]

Reports the median wall time of the repeats, the time per step, the steps that ran out of
budget (compute pair hard/overlap, element 5) and the ratio to the old default (layers,
1,000 iterations), which ran in the same invocation.
"""
import argparse
import os
import re
import statistics
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from bench import LMP, PLUGIN, SOURCE, loop_steps, median_and_all, report_table, run  # noqa: E402

CASES = [("layers, 1,000 (old default)", "layers", 1000), ("layers, 10,000", "layers", 10000),
         ("whole, 1,000", "whole", 1000), ("whole, 10,000 (default)", "whole", 10000)]


def agglomerate(wd, network, sweeps, strain):
    wall, out = run([LMP, "-in", os.path.join(SOURCE, "examples", "agglomerate", "in.agglomerate"),
                     "-log", "none", "-var", "plugin", PLUGIN, "-var", "St", "0.18", "-var", "strain",
                     str(strain), "-var", "snaps", "1000000", "-var", "network", network, "-var",
                     "sweeps", str(sweeps), "-var", "out", "bench"], wd)
    # the last thermo row's last column is the count of unconverged steps
    rows = [l.split() for l in out.splitlines() if re.match(r"^\s+\d+\s+\d", l)]
    done = re.search(r"WETAGG done .* E (\S+)", out)
    return wall, loop_steps(out), int(float(rows[-1][-1])), float(done.group(1))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--strain", type=float, default=10)
    ap.add_argument("--write-doc", default="")
    a = ap.parse_args()
    wd = tempfile.mkdtemp(prefix="wetagg-bench-network-")
    results = {}
    for rep in range(a.repeats):    # interleaved, so drifts of the machine hit all cases alike
        for label, network, sweeps in CASES:
            results.setdefault(label, []).append(agglomerate(wd, network, sweeps, a.strain))
    base = statistics.median(r[0] for r in results[CASES[0][0]])
    lines = [f"| St_def 0.18, {a.strain:g} strain units | wall time, median of {a.repeats} (s) | steps | "
             "ms per step | steps out of budget | E at the end | time vs old default |", "|---|---|---|---|---|---|---|"]
    for label, _, _ in CASES:
        rs = results[label]
        text, med = median_and_all([r[0] for r in rs])
        steps, unconv, e = rs[0][1], rs[0][2], rs[0][3]
        lines.append(f"| {label} | {text} | {steps} | {1000 * med / steps:.2f} | {unconv} | "
                     f"{e:.4f} | {med / base:.2f} |")
    report_table(lines, a.write_doc, "bench-network")


if __name__ == "__main__":
    main()
