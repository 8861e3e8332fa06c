#!/usr/bin/env python3
"""Benchmark (a report, not a test): neighbor lists in shear. The paper's granular phase
alone (10,000 disks at nu = 0.65, e = 0.5, 100 strain units; examples/hopkins-louge) with
LAMMPS's own rebuild check (which rebuilds every step in a sheared box) and with fix
neighbor/shear at two skins, the pairs from LAMMPS's list, from pair_style hard/overlap's own
list or found by the style each step within contact (neighbors lammps / own / contacts),
interleaved in one invocation, one core; medians of the repeats'
wall times (start-up included), neighbor builds, the time LAMMPS books under Neigh (its own
list builds; the style's own list is built within Pair), and the speed-up against LAMMPS's
check and list.

  python3 examples/bench/bench_neighbor.py [--repeats 3] [--strain 100] [--write-doc doc/performance.md]
"""
import argparse
import math
import os
import re
import statistics
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from bench import LMP, PLUGIN, SOURCE, median_and_all, report_table, run  # noqa: E402

CASES = [("LAMMPS's check (every step), skin 0.3 d, LAMMPS's list", "every", 0.3, "lammps"),
         ("LAMMPS's check (every step), skin 0.3 d, own list", "every", 0.3, "own"),
         ("LAMMPS's check (every step), skin 0.3 d, contacts each step", "every", 0.3, "contacts"),
         ("fix neighbor/shear, skin 0.5 d, own list", "shear", 0.5, "own"),
         ("fix neighbor/shear, skin 0.5 d, contacts each step", "shear", 0.5, "contacts"),
         ("fix neighbor/shear, skin 1.0 d, contacts each step", "shear", 1.0, "contacts")]


def deck(strain, rebuild, skin, neighbors):
    ld = math.sqrt(10000 * math.pi / 4 / 0.65)
    return [os.path.join(SOURCE, "examples", "hopkins-louge", "in.hopkins-louge"), "-var", "nu", "0.65",
            "-var", "e", "0.5", "-var", "Ld", f"{ld:.6f}", "-var", "f", "0.02", "-var", "strain", str(strain),
            "-var", "out", "hard", "-var", "save", "0", "-var", "final", "none.data",
            "-var", "rebuild", rebuild, "-var", "skin", str(skin), "-var", "neighbors", neighbors]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--strain", type=int, default=100)
    ap.add_argument("--write-doc", default="")
    a = ap.parse_args()
    wd = tempfile.mkdtemp(prefix="wetagg-bench-neighbor-")
    walls, builds, neigh = {}, {}, {}
    for _ in range(a.repeats):
        for label, rebuild, skin, neighbors in CASES:
            args = deck(a.strain, rebuild, skin, neighbors)
            wall, out = run([LMP, "-in", args[0], "-log", "none", "-var", "plugin", PLUGIN] + args[1:], wd)
            walls.setdefault(label, []).append(wall)
            builds[label] = sum(int(b) for b in re.findall(r"Neighbor list builds = (\d+)", out))
            neigh.setdefault(label, []).append(
                sum(float(t) for t in re.findall(r"^Neigh\s+\|\s+\S+\s+\|\s+\S+\s+\|\s+(\S+)", out, re.M)))
    base = statistics.median(walls[CASES[0][0]])
    lines = [f"| rebuilds, skin, list | wall time, median of {a.repeats} (s) | neighbor builds | LAMMPS's Neigh (s) | speed-up |",
             "|---|---|---|---|---|"]
    for label, *_ in CASES:
        text, med = median_and_all(walls[label])
        lines.append(f"| {label} | {text} | {builds[label]} | {statistics.median(neigh[label]):.2f} | "
                     f"{base / med:.2f} |")
    report_table(lines, a.write_doc, "bench-neighbor")


if __name__ == "__main__":
    main()
