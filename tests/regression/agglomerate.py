#!/usr/bin/env python3
"""Report (not yet a test): the Table 2 agglomerate case against the paper's statements.

Runs examples/agglomerate at St_def = 0.018 (150 strain units) and 0.18 (100), and prints
E, the mean orientation of the major axis and the number of (clockwise) rotations beside
the paper's: at St = 0.018 E stays below 1.3 up to strain 100, the orientation averages
30-60 degrees, about 2 (issue: 1-4) rotations in 150 strain units; E(100) at 0.18 clearly
above E(100) at 0.018.

  python3 tests/regression/agglomerate.py [--seed 20011] [--strain 150]
"""
import argparse
import concurrent.futures as cf
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import SOURCE, run_lmp  # noqa: E402


def run_case(st, strain, seed):
    with open(os.path.join(SOURCE, "examples", "agglomerate", "in.agglomerate")) as fh:
        deck = fh.read()
    tag = f"agg_St{st}_s{seed}"
    wd = os.path.join(os.getcwd(), tag)
    os.makedirs(wd, exist_ok=True)
    rc, out, _ = run_lmp(deck, variables={"St": st, "strain": strain, "seed": seed, "out": tag},
                         workdir=wd, timeout=3000)
    if rc != 0:
        print(out[-3000:])
        raise RuntimeError(f"{tag} failed")
    rows = [list(map(float, l.split())) for l in open(os.path.join(wd, tag + ".shape.dat"))
            if l.strip() and not l.startswith("#")]
    return rows


def at(rows, t):
    return min(rows, key=lambda r: abs(r[1] - t))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seed", type=int, default=20011)
    ap.add_argument("--strain", type=float, default=150)
    a = ap.parse_args()
    with cf.ThreadPoolExecutor(2) as pool:
        low = pool.submit(run_case, 0.018, a.strain, a.seed)
        high = pool.submit(run_case, 0.18, 100, a.seed)
        lo, hi = low.result(), high.result()
    # columns: step t E orientation rotations(ccw) major aspect xcm ycm dissipated
    e100_lo, e100_hi = at(lo, 100)[2], at(hi, 100)[2]
    emax_lo = max(r[2] for r in lo if r[1] <= 100)
    orient = [r[3] for r in lo if r[1] >= 10]
    rot150 = -at(lo, 150)[4]
    print(f"St 0.018: max E up to strain 100 = {emax_lo:.3f} (paper: below 1.3), E(100) = {e100_lo:.3f}")
    print(f"St 0.018: mean orientation (strain 10-{a.strain:g}) = {sum(orient)/len(orient):.1f} deg (paper: about 45, issue: 30-60)")
    print(f"St 0.018: clockwise rotations in {a.strain:g} strain = {rot150:.2f} (paper: about 2, issue: 1-4)")
    print(f"St 0.18:  E(100) = {e100_hi:.3f} vs {e100_lo:.3f} at St 0.018 (paper: much larger)")


if __name__ == "__main__":
    main()
