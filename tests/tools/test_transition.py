"""examples/agglomerate/transition.py on constructed results: the threshold crossing is the
log-linear interpolation between the bracketing grid points (exact value), a grid whose
first point already exceeds the threshold says so, a grid that never does says none, a
sweep.py output directory stands for its results.csv, and bad arguments give an ERROR.

  python3 tests/tools/test_transition.py     (no LAMMPS needed; under a second)"""
import math
import os
import subprocess
import sys
import tempfile

TESTS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPT = os.path.join(os.path.dirname(TESTS), "examples", "agglomerate", "transition.py")
sys.path.insert(0, TESTS)
sys.path.insert(0, os.path.dirname(SCRIPT))
from wetagg_testlib import Checks  # noqa: E402
import transition  # noqa: E402

c = Checks()
# means 1.01, 1.05, 1.20 at St 0.001, 0.01, 0.1: 1.1 is crossed a third of the way (in
# log St) from 0.01 to 0.1
points = {0.001: [1.00, 1.02], 0.01: [1.04, 1.06], 0.1: [1.10, 1.30]}
x = transition.crossing(points, 1.1)
c.check(x is not None and abs(x - 10 ** (-2 + 1 / 3)) < 1e-12, f"crossing of 1.1 at 10^(-5/3) ({x})")
c.check(transition.crossing(points, 1.005) == 0.001, "first grid point already above: the smallest St_def")
c.check(transition.crossing(points, 1.5) is None, "never above: None")
lo, hi, none = transition.bootstrap(points, 1.1, n=400)
c.check(lo <= x and (hi >= x) and 0 < none < 400,
        f"bootstrap range brackets the crossing ({lo:.4g} - {hi:.4g}), some resamplings without one ({none})")
c.check(math.isinf(hi) == (none > 0.16 * 400), "the 84 % point is above the grid when over 16 % have none")

with tempfile.TemporaryDirectory(prefix="wetagg-transition-") as work:
    path = os.path.join(work, "results.csv")
    with open(path, "w") as fh:
        fh.write("model,St_def,d_a,d_a_over_d_p,seed,E_100\n")
        for st, es in points.items():
            for seed, e in enumerate(es):
                fh.write(f"bridges,{st:g},0.2,21.91,{seed},{e}\n")

    def run(*args, results=path):
        p = subprocess.run([sys.executable, SCRIPT, results, *args], stdout=subprocess.PIPE,
                           stderr=subprocess.STDOUT, text=True, timeout=60)
        return p.returncode, p.stdout

    rc, out = run()
    c.check(rc == 0 and "| bridges | 21.91 | 2 | 0.0215 | 0.01 (1.050) - 0.1 (1.200) |" in out,
        f"table line with the crossing and its bracketing grid points ({out.strip()[-160:]})")
    rc, out = run("--threshold", "2")
    c.check(rc == 0 and "none in the grid" in out, "no crossing: 'none in the grid'")
    rc, out = run("--threshold", "0.9")
    c.check(rc != 0 and "ERROR:" in out and "0.9" in out, f"threshold at or below 1: ERROR naming it ({out.strip()})")
    rc, out = run(results=work)
    c.check(rc == 0 and "| bridges | 21.91 | 2 | 0.0215 |" in out,
            f"sweep.py's output directory stands for its results.csv ({out.strip()[-120:]})")
    missing = os.path.join(work, "nothing.csv")
    rc, out = run(results=missing)
    c.check(rc != 0 and "ERROR:" in out and missing in out and "Traceback" not in out,
            f"a missing results file: ERROR naming it, no traceback ({out.strip()})")
    rc, out = run("--strain", "50")
    c.check(rc != 0 and "ERROR:" in out and "E_50" in out, f"a strain the CSV lacks: ERROR naming the column ({out.strip()})")
c.finish()
