#!/usr/bin/env python3
"""Benchmark (a report, not a test): the cost of line-buffered output. Once the WETAGG
plugin is loaded, screen and log are line-buffered (doc/wetagg.rst). The worst case for
that is a deck that writes a thermo line every step: here a small stock LAMMPS system
(400 LJ atoms in 2D, 20,000 steps, thermo 1, log to a file, screen to a pipe) run with
and without `plugin load` in front, interleaved in one invocation; medians of the
repeats' wall times (start-up included) and their ratio.

  python3 examples/bench/bench_output.py [--repeats 5] [--steps 20000] [--write-doc doc/performance.md]
"""
import argparse
import os
import statistics
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from bench import LMP, PLUGIN, median_and_all, run, write_between  # noqa: E402

DECK = """{load}
units lj
dimension 2
atom_style atomic
lattice sq 0.7
region box block 0 20 0 20 -0.5 0.5
create_box 1 box
create_atoms 1 box
mass 1 1.0
velocity all create 1.0 4928
pair_style lj/cut 2.5
pair_coeff 1 1 1.0 1.0
fix 1 all nve
fix 2 all enforce2d
thermo 1
run {steps}
"""


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--write-doc", default="")
    a = ap.parse_args()
    wd = tempfile.mkdtemp(prefix="wetagg-bench-output-")
    cases = [("stock buffering (no plugin)", ""), ("line-buffered (plugin loaded)", f"plugin load {PLUGIN}\nwetagg")]
    for label, load in cases:
        with open(os.path.join(wd, f"in.{len(load)}"), "w") as fh:
            fh.write(DECK.format(load=load, steps=a.steps))
    walls = {label: [] for label, _ in cases}
    for _ in range(a.repeats):
        for label, load in cases:
            wall, _ = run([LMP, "-in", f"in.{len(load)}", "-log", "log.bench"], wd)
            walls[label].append(wall)
    base = statistics.median(walls[cases[0][0]])
    lines = [f"| output | wall time, median of {a.repeats} (s) | ratio |", "|---|---|---|"]
    for label, _ in cases:
        text, med = median_and_all(walls[label])
        lines.append(f"| {label} | {text} | {med / base:.3f} |")
    report = "\n".join(lines) + "\n"
    print(report)
    if a.write_doc:
        write_between(a.write_doc, "bench-output", report)


if __name__ == "__main__":
    main()
