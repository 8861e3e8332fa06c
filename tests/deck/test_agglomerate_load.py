"""The Table 2 deck's load output (examples/agglomerate/in.agglomerate -var stress yes): the
agglomerate's summed per-atom virial, collisions alone and all contributions, written
every 'every' steps (doc/validation.md uses it to compare the load at two overlap set
points). With the paper's drag (fix binder/stokes adds no virial) the two must agree to the
last bit; with bridges the total must include the bridges' impulses, so it differs; the
agglomerate is compressed by the granular pressure in both (positive mean pressure)."""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import SOURCE, Checks, run_ok  # noqa: E402

c = Checks()
DECK = open(os.path.join(SOURCE, "examples", "agglomerate", "in.agglomerate")).read()

for binder in ("rigid", "bridges"):
    _, wd = run_ok(DECK, variables={"binder": binder, "strain": 1, "stress": "yes", "N": 3000, "out": "agg"})
    rows = []
    with open(os.path.join(wd, "agg.stress.dat")) as fh:
        for line in fh:
            if line.startswith("#"):
                continue
            rows.append([float(w) for w in line.split()])
    finite = all(math.isfinite(v) for r in rows for v in r)
    # columns: step, strain, pair xx, yy, xy, all xx, yy, xy (sums of stress/atom: -virial)
    pressure = -sum(r[2] + r[3] for r in rows) / (2 * len(rows))
    same = all(r[2:5] == r[5:8] for r in rows)
    differs = sum(1 for r in rows if r[2:5] != r[5:8])
    c.check(len(rows) > 10 and rows[-1][1] > 1.0 and finite,
            f"{binder}: {len(rows)} rows to strain {rows[-1][1]:.2f}, all finite")
    c.check(pressure > 0.0, f"{binder}: the agglomerate carries a compressive load (mean pair pressure "
            f"{pressure:.4g})")
    if binder == "rigid":
        c.check(same, "rigid: the collisions' virial is the whole virial (fix binder/stokes adds none)")
    else:
        c.check(differs > len(rows) // 2,
                f"bridges: the whole virial includes the bridges' impulses ({differs} of {len(rows)} rows differ)")
c.finish()
