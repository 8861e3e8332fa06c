#!/usr/bin/env python3
"""Long-run statistics on 1 and 2 ranks (outside CI, about 5 minutes on 2 cores): the
Table 2 case with the paper's drag at St_def 0.18 and with breaking bridges at St_def 0.043
(rupture 0.3 d, where the agglomerate flows and elongates), 3 seeds each, 20 strain units,
on 1 rank and on 2 ranks with the processor boundary through the agglomerate (the deck's
default grid on 2 ranks, 1 by 2: the cut at y = L/2 passes through the recentred
agglomerate at every step). The first 50 steps agree to round-off (tests/deck/test_rank_invariance.py); over a
long run the trajectories may part (a touching pair's collision is decided by the last
bit of its distance, doc/validation.md "Decomposition"), so what must agree is the
statistics: asserted, for E, the gyration aspect ratio and the rotations at strain 10 and
20, that the means over the seeds differ by less than 3 combined standard errors (plus
1e-9 where the runs stayed identical). The largest per-seed difference is reported, which
shows whether the runs parted at all.

  python3 tests/regression/ranks_long.py [--strain 20] [--seeds 20011 31337 777]
"""
import argparse
import concurrent.futures as cf
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import SOURCE, Checks, run_lmp  # noqa: E402

# columns of in.agglomerate's shape file
T, E, ROT_CCW, ASPECT = 1, 2, 4, 6
CASES = {"drag St 0.18": {"St": 0.18}, "bridges St 0.043": {"St": 0.043, "binder": "bridges", "rupture": 0.3}}


def run_case(label, variables, seed, nprocs, strain):
    with open(os.path.join(SOURCE, "examples", "agglomerate", "in.agglomerate")) as fh:
        deck = fh.read()
    tag = f"ranks_{label.replace(' ', '_')}_s{seed}_np{nprocs}"
    wd = os.path.join(os.getcwd(), tag)
    os.makedirs(wd, exist_ok=True)
    rc, out, _ = run_lmp(deck, variables=dict(variables, seed=seed, strain=strain, out="agg", snaps=1000000),
                         nprocs=nprocs, workdir=wd, timeout=3600)
    rows = []
    if rc == 0:
        for line in open(os.path.join(wd, "agg.shape.dat")):
            if line.strip() and not line.startswith("#"):
                rows.append([float(x) for x in line.split()])
    return (label, seed, nprocs), rc, rows, out


def at(rows, t, col):
    return min(rows, key=lambda r: abs(r[T] - t))[col]


def mean_se(values):
    m = sum(values) / len(values)
    if len(values) < 2:
        return m, 0.0
    return m, math.sqrt(sum((v - m) ** 2 for v in values) / (len(values) - 1) / len(values))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--strain", type=float, default=20)
    ap.add_argument("--seeds", type=int, nargs="+", default=[20011, 31337, 777])
    args = ap.parse_args()
    c = Checks()
    jobs = [(label, v, seed, np_) for label, v in CASES.items() for seed in args.seeds for np_ in (2, 1)]
    results = {}
    # a 2-rank run takes both cores: run them one at a time, the 1-rank runs two at a time
    with cf.ThreadPoolExecutor(1) as pool:
        for key, rc, rows, out in pool.map(lambda j: run_case(*j, args.strain), [j for j in jobs if j[3] == 2]):
            results[key] = (rc, rows, out)
    with cf.ThreadPoolExecutor(2) as pool:
        for key, rc, rows, out in pool.map(lambda j: run_case(*j, args.strain), [j for j in jobs if j[3] == 1]):
            results[key] = (rc, rows, out)
    for key, (rc, rows, out) in sorted(results.items()):
        if rc != 0:
            print(out[-3000:])
        c.check(rc == 0 and rows and rows[-1][T] >= args.strain - 0.5, f"{key}: ran to strain {args.strain:g}")
    if c.failed:
        c.finish()
    for label in CASES:
        for t in (args.strain / 2, args.strain):
            for name, col in (("E", E), ("aspect", ASPECT), ("rotations ccw", ROT_CCW)):
                one = [at(results[(label, s, 1)][1], t, col) for s in args.seeds]
                two = [at(results[(label, s, 2)][1], t, col) for s in args.seeds]
                (m1, se1), (m2, se2) = mean_se(one), mean_se(two)
                bound = 3 * math.hypot(se1, se2) + 1e-9
                apart = max(abs(a - b) for a, b in zip(one, two))
                c.check(abs(m1 - m2) < bound,
                        f"{label}, strain {t:g}, {name}: 1 rank {m1:.4f} +- {se1:.4f}, 2 ranks {m2:.4f} +- {se2:.4f} "
                        f"(|diff| {abs(m1 - m2):.4f} < {bound:.4f}; largest per-seed difference {apart:.2e})")
    c.finish()


if __name__ == "__main__":
    main()
