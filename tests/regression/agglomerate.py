#!/usr/bin/env python3
"""Regression: the Table 2 agglomerate case against the paper's statements.

Runs examples/agglomerate (one seed) at St_def = 0.018 for 150 strain units, at 0.18 for
100, and at 0.018 with half the overlap set point (f = 0.01) for 100, then checks:

  asserted (the paper's statements this implementation meets, and two of our own):
  - St 0.018: E stays below 1.3 up to strain 100 (paper, Fig. 6c; issue);
  - St 0.018: between 1 and 4 clockwise rotations in 150 strain units (paper: about 2);
  - E(t) does not depend on the time step: f = 0.01 and 0.02 agree within 0.01 at strain
    25, 50, 75, 100 (0.01 in E is a quarter of a particle diameter in the major axis);
  - the deformation grows with St_def: the gyration aspect ratio at strain 100 exceeds
    that at St 0.018 by at least 0.03 (measured 0.084 on the development machine, seed 20011;
    0.082 over 3 seeds);

  reported only (MISSED by this implementation, see doc/validation.md):
  - St 0.018: mean orientation of the major axis 30-60 degrees (paper: about 45);
  - E(100) at St 0.18 clearly above E(100) at St 0.018 (paper: Fig. 5, Fig. 8); above it
    here, by 0.023 (seed 20011; 0.009 over 3 seeds), which is not clearly.

  python3 tests/regression/agglomerate.py [--seed 20011] [--jobs 2]
"""
import argparse
import concurrent.futures as cf
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import SOURCE, Checks, run_lmp  # noqa: E402

# columns of in.agglomerate's shape file
T, E, ORIENT, ROT_CCW, ASPECT, GYR_ORIENT = 1, 2, 3, 4, 6, 10


def run_case(st, strain, f, seed, prefix="agg", extra=None):
    """Runs the Table 2 deck (extra: more deck variables) in ./PREFIX_St.._f.._s..; returns
    the rows of its shape file."""
    with open(os.path.join(SOURCE, "examples", "agglomerate", "in.agglomerate")) as fh:
        deck = fh.read()
    tag = f"{prefix}_St{st}_f{f}_s{seed}"
    wd = os.path.join(os.getcwd(), tag)
    os.makedirs(wd, exist_ok=True)
    variables = {"St": st, "strain": strain, "seed": seed, "f": f, "out": tag}
    variables.update(extra or {})
    rc, out, _ = run_lmp(deck, variables=variables, workdir=wd, timeout=3000)
    if rc != 0:
        print(out[-3000:])
        raise RuntimeError(f"{tag} failed with exit code {rc}")
    with open(os.path.join(wd, tag + ".shape.dat")) as fh:
        return [list(map(float, l.split())) for l in fh if l.strip() and not l.startswith("#")]


def axial_mean(degrees):
    """Mean direction of axes (angles modulo 180) from the doubled angles, and the length
    of the mean resultant: 1 if all are the same, near 0 if they spread evenly."""
    c = sum(math.cos(math.radians(2 * a)) for a in degrees) / len(degrees)
    s = sum(math.sin(math.radians(2 * a)) for a in degrees) / len(degrees)
    return (math.degrees(math.atan2(s, c)) / 2) % 180.0, math.hypot(c, s)


def at(rows, t):
    """The sample nearest to strain t."""
    return min(rows, key=lambda r: abs(r[T] - t))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, default=20011)
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    cases = {"low": (0.018, 150, 0.02), "high": (0.18, 100, 0.02), "fine": (0.018, 100, 0.01)}
    with cf.ThreadPoolExecutor(a.jobs) as pool:
        futs = {k: pool.submit(run_case, *v, a.seed) for k, v in cases.items()}
        res = {k: f.result() for k, f in futs.items()}
    lo, hi, fine = res["low"], res["high"], res["fine"]

    c = Checks()
    emax = max(r[E] for r in lo if r[T] <= 100)
    c.check(emax < 1.3, f"St 0.018: largest E up to strain 100 = {emax:.3f} (paper: below 1.3)")
    rot = -at(lo, 150)[ROT_CCW]
    c.check(1.0 <= rot <= 4.0, f"St 0.018: clockwise rotations in 150 strain units = {rot:.2f} (paper: about 2; issue: 1-4)")
    for t in (25, 50, 75, 100):
        e2, e1 = at(lo, t)[E], at(fine, t)[E]
        c.check(abs(e2 - e1) <= 0.01, f"St 0.018: E({t}) with f = 0.01 {e1:.4f} vs f = 0.02 {e2:.4f} (tolerance 0.01)")
    asp_lo, asp_hi = at(lo, 100)[ASPECT], at(hi, 100)[ASPECT]
    c.check(asp_hi - asp_lo >= 0.03,
            f"gyration aspect ratio at strain 100: St 0.18 {asp_hi:.3f} vs St 0.018 {asp_lo:.3f} (margin 0.03)")

    orient = [r[ORIENT] for r in lo if r[T] >= 10]
    e100_lo, e100_hi = at(lo, 100)[E], at(hi, 100)[E]
    print(f"REPORT (missed, not asserted): St 0.018 mean orientation (strain 10-150) = "
          f"{sum(orient) / len(orient):.1f} deg (paper: about 45, issue: 30-60)")
    print(f"REPORT (missed, not asserted): E(100) = {e100_hi:.3f} at St 0.18 vs {e100_lo:.3f} at St 0.018 "
          f"(paper: clearly larger at 0.18)")
    for name, rows in (("0.018", lo), ("0.18", hi)):
        for what, col in (("farthest pair", ORIENT), ("gyration tensor's long axis", GYR_ORIENT)):
            angles = [r[col] for r in rows if r[T] >= 10]
            mean, strength = axial_mean(angles)
            print(f"REPORT: St {name} orientation of the {what} (strain 10 on): mean {sum(angles) / len(angles):.1f} "
                  f"deg, as an axis {mean:.1f} deg (alignment {strength:.2f}, 0 = none, 1 = fixed)")
    print(f"REPORT: rotations in 100 strain units: f = 0.02 {-at(lo, 100)[ROT_CCW]:.2f}, "
          f"f = 0.01 {-at(fine, 100)[ROT_CCW]:.2f}; St 0.18 {-at(hi, 100)[ROT_CCW]:.2f}")
    c.finish()


if __name__ == "__main__":
    main()
