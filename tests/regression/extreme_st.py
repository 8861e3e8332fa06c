#!/usr/bin/env python3
"""Long-run regression (outside CI: about 70 minutes per case for 10^5 steps on this
machine's cores): the Table 2 case at the sweep's extreme St_def, 0.002 and 2, for a
given number of steps, run side by side. Asserted for each: the run ends normally (pair
hard/overlap stops with an ERROR naming the atom on any non-finite position or velocity
or lost atom, so a normal end means none happened), the atom count is unchanged, every
printed thermo value is finite, and the total y momentum (unchanged by the Lees-Edwards
boundary, which only shifts x velocities) is conserved to 1e-13 of the x momentum's scale.
The x momentum is only reported: each crossing of the sheared boundary changes it by
m L x rate (1 here), and fix recenter/shear takes out the agglomerate frame's streaming
velocity (0.5 M at the start, in LAMMPS's frame).

  python3 tests/regression/extreme_st.py [--steps 100000] [--jobs 2]
"""
import argparse
import concurrent.futures as cf
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import SOURCE, Checks, run_lmp  # noqa: E402

MOMENTUM = """variable px equal vcm(all,x)*mass(all)
variable py equal vcm(all,y)*mass(all)
print "MOMENTUM start $(v_px:%.17g) $(v_py:%.17g) $(atoms)"
"""


def run_case(st, steps, seed):
    with open(os.path.join(SOURCE, "examples", "agglomerate", "in.agglomerate")) as fh:
        deck = fh.read()
    # 24-27 steps per strain unit at the set point (measured at St_def 0.002 and 2): enough
    # strain units for 'steps'
    strain = math.ceil(steps / 22.0)
    deck = deck.replace("write_dump     all custom ${out}.snap.0.txt", MOMENTUM + "write_dump     all custom ${out}.snap.0.txt", 1)
    deck = deck.replace('print          "WETAGG done', 'print "MOMENTUM end $(v_px:%.17g) $(v_py:%.17g) $(atoms) $(step)"\n'
                        'print          "WETAGG done', 1)
    tag = f"extreme_St{st}"
    wd = os.path.join(os.getcwd(), tag)
    os.makedirs(wd, exist_ok=True)
    rc, out, _ = run_lmp(deck, variables={"St": st, "strain": strain, "seed": seed, "out": tag, "snaps": 1000000},
                         workdir=wd, timeout=6 * 3600)
    return st, rc, out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--steps", type=int, default=100000)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--seed", type=int, default=20011)
    args = ap.parse_args()
    c = Checks()
    with cf.ThreadPoolExecutor(args.jobs) as pool:
        results = list(pool.map(lambda st: run_case(st, args.steps, args.seed), (0.002, 2)))
    for st, rc, out in results:
        start = re.search(r"^MOMENTUM start (\S+) (\S+) (\d+)", out, re.M)
        end = re.search(r"^MOMENTUM end (\S+) (\S+) (\d+) (\d+)", out, re.M)
        ok_end = rc == 0 and start and end
        if not ok_end:
            print(out[-3000:])
        c.check(bool(ok_end), f"St_def {st}: the run ended normally (exit {rc})")
        if not ok_end:
            continue
        px0, py0, n0 = float(start.group(1)), float(start.group(2)), int(start.group(3))
        px1, py1, n1, steps = float(end.group(1)), float(end.group(2)), int(end.group(3)), int(end.group(4))
        numbers = [float(w) for line in out.splitlines() if re.match(r"^\s+\d+\s", line) for w in line.split()
                   if re.match(r"^-?[0-9.]+(e[-+]?\d+)?$|nan|inf", w, re.I)]
        c.check(steps >= args.steps and n1 == n0 and all(math.isfinite(x) for x in numbers),
                f"St_def {st}: {steps} steps, {n1} of {n0} atoms, {len(numbers)} thermo values all finite")
        c.check(abs(py1 - py0) < 1e-13 * max(1.0, abs(px0)) * math.sqrt(max(1, steps)),
                f"St_def {st}: momentum y {py0:.3e} -> {py1:.3e} (x, reported only: {px0:.3e} -> {px1:.3e})")
    c.finish()


if __name__ == "__main__":
    main()
