"""The overlap set point: between runs the time step is corrected so the mean overlap at
detection comes to the target fraction f, and the imposed shear rate is untouched, so the
elapsed strain (from the box tilt) equals shear_rate x elapsed time."""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import SOURCE, Checks, run_ok  # noqa: E402

c = Checks()
with open(os.path.join(SOURCE, "examples", "hopkins-louge", "in.hopkins-louge")) as fh:
    deck = fh.read()


def chunks(out):
    pat = re.compile(r"^WETAGG chunk (\d+) time (\S+) dt (\S+) mean_overlap (\S+) max_overlap (\S+) "
                     r"collisions_per_step \S+ xy (\S+) ly (\S+)", re.M)
    return [tuple(float(x) for x in m.groups()) for m in pat.finditer(out)]


results = {}
for f in (0.02, 0.01):
    out, wd = run_ok(deck, variables={"nu": 0.5, "Ld": 30, "f": f, "strain": 12, "chunk": 1.0, "out": "sp"})
    ch = chunks(out)
    results[f] = ch
    last = ch[-1]
    tail = [x[3] for x in ch[-4:]]
    mean_tail = sum(tail) / len(tail)
    c.check(abs(mean_tail - f) < 0.05 * f,
            f"f = {f}: mean overlap at detection over the last 4 chunks {mean_tail:.5f} "
            f"(chunks: {', '.join('%.5f' % x for x in tail)}; dt {last[2]:.5f}, max {last[4]:.4f})")
    m = re.search(r"WETAGG done time (\S+) xy (\S+) ly (\S+)", out)
    tend, xy, ly = (float(x) for x in m.groups())
    # the tilt flips by one box length lx = ly whenever |xy| passes lx/2, so the strain
    # modulo 1 is fixed; time and (tilt/ly mod 1) must agree to round-off
    frac_t = (tend + 0.5) % 1.0
    frac_xy = (xy / ly + 0.5) % 1.0
    c.check(abs(frac_t - frac_xy) < 1e-9,
            f"f = {f}: elapsed time {tend:.6f}, tilt/ly {xy/ly:.9f}: strain = rate x time to {abs(frac_t-frac_xy):.1e}")
    # and at the end of every chunk, each with its own time step
    worst = max(abs((ch_[1] + 0.5) % 1.0 - (ch_[5] / ch_[6] + 0.5) % 1.0) for ch_ in ch)
    c.check(worst < 1e-9 and len(set(round(x[2], 8) for x in ch)) > 1,
            f"f = {f}: strain = rate x time at every chunk end across {len(ch)} time steps (worst {worst:.1e})")

ratio = results[0.02][-1][2] / results[0.01][-1][2]
c.check(1.8 < ratio < 2.2, f"halving f halves dt: dt(0.02)/dt(0.01) = {ratio:.3f}")
c.finish()
