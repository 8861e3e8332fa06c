#!/usr/bin/env python3
"""Benchmark (a report, not a test): MPI ranks. The paper's granular phase alone (10,000
disks at nu = 0.65, e = 0.5, 100 strain units; examples/hopkins-louge) and the Table 2
agglomerate (examples/agglomerate, St_def 0.18, 10 strain units), each on 1 and 2 ranks,
interleaved in one invocation; medians of the repeats' wall times (the whole process: one
rank runs without mpirun, so the launcher's start-up is counted against the others) and of
their LAMMPS loop times (the sum of the deck's runs' "Loop time": the simulation without
start-up), and the speed-ups against one rank by each.

  python3 examples/bench/bench_ranks.py [--repeats 3] [--ranks 1 2] [--write-doc doc/performance.md]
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
from bench import LMP, PLUGIN, SOURCE, loop_steps, median_and_all, report_table, run  # noqa: E402

MPIRUN = os.environ.get("WETAGG_MPIRUN", "mpirun")


def loop_time(out):
    """The sum of the LAMMPS runs' loop times (s) in a deck's output."""
    return sum(float(m.group(1)) for m in re.finditer(r"^Loop time of (\S+) on \d+ procs", out, re.M))


def granular(strain=100):
    ld = math.sqrt(10000 * math.pi / 4 / 0.65)
    return [os.path.join(SOURCE, "examples", "hopkins-louge", "in.hopkins-louge"), "-var", "nu", "0.65",
            "-var", "e", "0.5", "-var", "Ld", f"{ld:.6f}", "-var", "f", "0.02", "-var", "strain", str(strain),
            "-var", "out", "hard", "-var", "save", "0", "-var", "final", "none.data"]


def agglomerate(strain=10):
    return [os.path.join(SOURCE, "examples", "agglomerate", "in.agglomerate"), "-var", "St", "0.18",
            "-var", "strain", str(strain), "-var", "snaps", "1000000", "-var", "out", "bench"]


CASES = [("granular phase, 100 strain units", granular), ("agglomerate, St 0.18, 10 strain units", agglomerate)]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--ranks", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--write-doc", default="")
    a = ap.parse_args()
    wd = tempfile.mkdtemp(prefix="wetagg-bench-ranks-")
    env_ok = {"OMPI_ALLOW_RUN_AS_ROOT": "1", "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1"}
    os.environ.update({k: os.environ.get(k, v) for k, v in env_ok.items()})
    walls, loops, steps = {}, {}, {}
    for _ in range(a.repeats):
        for label, deck in CASES:
            for n in a.ranks:
                args = [LMP, "-in", deck()[0], "-log", "none", "-var", "plugin", PLUGIN] + deck()[1:]
                if n > 1:
                    args = [MPIRUN, "-np", str(n), "--oversubscribe"] + args
                wall, out = run(args, wd)
                walls.setdefault((label, n), []).append(wall)
                loops.setdefault((label, n), []).append(loop_time(out))
                steps[(label, n)] = loop_steps(out)
    lines = [f"| case | ranks | wall time, median of {a.repeats} (s) | speed-up vs 1 rank | "
             f"loop time, median of {a.repeats} (s) | speed-up vs 1 rank | steps |", "|---|---|---|---|---|---|---|"]
    for label, _ in CASES:
        one = statistics.median(walls[(label, a.ranks[0])])
        one_loop = statistics.median(loops[(label, a.ranks[0])])
        for n in a.ranks:
            text, med = median_and_all(walls[(label, n)])
            loop_text, loop_med = median_and_all(loops[(label, n)])
            lines.append(f"| {label} | {n} | {text} | {one / med:.2f} | {loop_text} | {one_loop / loop_med:.2f} | "
                         f"{steps[(label, n)]} |")
    report_table(lines, a.write_doc, "bench-ranks")


if __name__ == "__main__":
    main()
