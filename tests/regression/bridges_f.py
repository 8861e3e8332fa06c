#!/usr/bin/env python3
"""Regression: with the bridge model, E(t) of the Table 2 case at St_def = 0.018 does not
depend on the overlap set point f (0.02 against 0.01, i.e. on the time step) beyond the
scatter between seeds.

Runs examples/agglomerate with -var binder bridges (constant law, no rupture) for each
seed at f = 0.02 and 0.01 and compares the seed means of E at every --every strain units:
the difference must lie within 3 combined standard errors of the two means (from the
spread over the seeds; at least --floor, so that seeds that have not yet parted do not
make the test stricter than the solver tolerance). Also reported: the largest difference
in units of the standard error, and the rotation counts.

Asserted from strain --assert-from (20) on; earlier samples are reported only. Up to about
strain 10, E grows faster at the smaller f by 0.01-0.02 (E(5): 1.085, 1.096, 1.106 at f
0.02, 0.01, 0.005 over 3 seeds, standard errors 0.002-0.003; E(10) in session 12: +0.023 at
3.3 combined standard errors). That is a real dependence on the time step, measured and
traced in doc/validation.md ("Where the time-step dependence comes from") to the granular
phase at the Table 2 density (its temperature rises by 5 % from f 0.02 to 0.01 with the
paper's drag too, and with the granular phase alone), not to the bridge integration; it is
printed as MISSED whenever it exceeds the tolerance, so it stays visible.

  python3 tests/regression/bridges_f.py [--seeds 20011 31337 777] [--strain 40] [--every 10]
"""
import argparse
import concurrent.futures as cf
import math
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from agglomerate import E, ROT_CCW, T, at, run_case  # noqa: E402
from wetagg_testlib import Checks  # noqa: E402


def mean_se(values):
    return statistics.mean(values), statistics.stdev(values) / math.sqrt(len(values))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[20011, 31337, 777])
    ap.add_argument("--strain", type=float, default=40.0)
    ap.add_argument("--every", type=float, default=10.0)
    ap.add_argument("--floor", type=float, default=0.002, help="smallest tolerance in E")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--assert-from", type=float, default=20.0,
                    help="first strain at which the difference is asserted (earlier: reported)")
    a = ap.parse_args()
    if len(a.seeds) < 2:
        sys.exit("ERROR: --seeds needs at least 2 seeds (the noise is their spread)")
    with cf.ThreadPoolExecutor(a.jobs) as pool:
        futs = {(f, s): pool.submit(run_case, 0.018, a.strain, f, s, "bridges", {"binder": "bridges"})
                for f in (0.02, 0.01) for s in a.seeds}
        res = {k: v.result() for k, v in futs.items()}

    c = Checks()
    times = [a.every * k for k in range(1, int(a.strain / a.every + 1e-9) + 1)]
    worst = 0.0
    print("| strain | E, f = 0.02 (mean +- SE) | E, f = 0.01 | difference | tolerance |")
    print("|---|---|---|---|---|")
    for t in times:
        m2, s2 = mean_se([at(res[(0.02, s)], t)[E] for s in a.seeds])
        m1, s1 = mean_se([at(res[(0.01, s)], t)[E] for s in a.seeds])
        tol = max(3.0 * math.hypot(s1, s2), a.floor)
        worst = max(worst, abs(m1 - m2) / max(math.hypot(s1, s2), 1e-12))
        print(f"| {t:g} | {m2:.4f} +- {s2:.4f} | {m1:.4f} +- {s1:.4f} | {m1 - m2:+.4f} | {tol:.4f} |")
        what = (f"E({t:g}) over {len(a.seeds)} seeds: f = 0.01 {m1:.4f} +- {s1:.4f} vs f = 0.02 {m2:.4f} +- {s2:.4f} "
                f"(difference {m1 - m2:+.4f}, tolerance {tol:.4f})")
        if t >= a.assert_from - 1e-9:
            c.check(abs(m1 - m2) <= tol, what)
        else:
            print(("REPORT: within the tolerance, " if abs(m1 - m2) <= tol else
                   "MISSED (reported only: the granular phase's early f-dependence, see the docstring): ") + what)
    print(f"REPORT: largest difference {worst:.2f} combined standard errors")
    for f in (0.02, 0.01):
        rots = [-at(res[(f, s)], a.strain)[ROT_CCW] for s in a.seeds]
        print(f"REPORT: f = {f}: clockwise rotations in {a.strain:g} strain units "
              + ", ".join(f"{r:.2f}" for r in rots))
    last = {f: [at(res[(f, s)], a.strain)[T] for s in a.seeds] for f in (0.02, 0.01)}
    c.check(all(abs(x - a.strain) < 1.5 for v in last.values() for x in v),
            f"every run reached strain {a.strain:g} (last samples at {last})")
    c.finish()


if __name__ == "__main__":
    main()
