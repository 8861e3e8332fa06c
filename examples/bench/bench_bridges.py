#!/usr/bin/env python3
"""Benchmark (a report, not a test): the cost of the bridge model. The Table 2 agglomerate
(examples/agglomerate) with the paper's drag (-var binder rigid), with viscous bridges
(-var binder bridges, the default contacts no), with bridges and contacts (-var contacts
yes) and with bridges and speculative contacts (-var speculative yes), at St_def 0.018 and 0.18, 10 strain units each, one core, interleaved in one
invocation; medians of the repeats' wall times (start-up included), time per strain unit,
and the ratio to the paper's drag at each St_def.

  python3 examples/bench/bench_bridges.py [--repeats 3] [--strain 10] [--write-doc doc/performance.md]
"""
import argparse
import os
import re
import statistics
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from bench import LMP, PLUGIN, SOURCE, median_and_all, report_table, run  # noqa: E402


def deck(st, binder, strain):
    """binder: rigid, bridges, bridges+contacts or bridges+speculative"""
    model, _, option = binder.partition("+")
    return [os.path.join(SOURCE, "examples", "agglomerate", "in.agglomerate"), "-var", "St", str(st),
            "-var", "strain", str(strain), "-var", "snaps", "1000000", "-var", "out", "bench",
            "-var", "binder", model] + (["-var", option, "yes"] if option else [])


def simulated_strain(out):
    return float(re.findall(r"^WETAGG done time (\S+)", out, re.M)[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--strain", type=int, default=10)
    ap.add_argument("--write-doc", default="")
    a = ap.parse_args()
    wd = tempfile.mkdtemp(prefix="wetagg-bench-bridges-")
    cases = [(st, binder) for st in (0.018, 0.18) for binder in ("rigid", "bridges", "bridges+contacts",
                                                                     "bridges+speculative")]
    walls, strains = {}, {}
    for _ in range(a.repeats):
        for st, binder in cases:
            args = deck(st, binder, a.strain)
            wall, out = run([LMP, "-in", args[0], "-log", "none", "-var", "plugin", PLUGIN] + args[1:], wd)
            walls.setdefault((st, binder), []).append(wall)
            strains[(st, binder)] = simulated_strain(out)
    lines = [f"| St_def | binder | wall time, median of {a.repeats} (s) | strain run | s per strain unit | / rigid |",
             "|---|---|---|---|---|---|"]
    for st, binder in cases:
        text, med = median_and_all(walls[(st, binder)])
        per = med / strains[(st, binder)]
        base = statistics.median(walls[(st, "rigid")]) / strains[(st, "rigid")]
        lines.append(f"| {st} | {binder} | {text} | {strains[(st, binder)]:.1f} | {per:.3f} | {per / base:.2f} |")
    report_table(lines, a.write_doc, "bench-bridges")


if __name__ == "__main__":
    main()
