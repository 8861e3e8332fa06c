"""tools/overlap_depth.py on a constructed dump: two frames of a sheared (triclinic) periodic
box with known overlaps, one of them across the tilted periodic boundary, where the nearest
image is offset by the tilt; agglomerate-agglomerate, agglomerate-other and pairs beyond half
counted apart; other-other pairs ignored.

  python3 tests/tools/test_overlap_depth.py     (no LAMMPS needed; under a second)"""
import os
import subprocess
import sys
import tempfile

TESTS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPT = os.path.join(os.path.dirname(TESTS), "tools", "overlap_depth.py")
sys.path.insert(0, TESTS)
from wetagg_testlib import Checks  # noqa: E402

# box x in [0, 10), y in [0, 10), tilt xy = 3; radii 0.5 (contact distance 1)
LX, LY, XY = 10.0, 10.0, 3.0


def frame(step, atoms):
    """a triclinic dump frame; LAMMPS writes the bounding box of the tilted cell"""
    lines = ["ITEM: TIMESTEP", str(step), "ITEM: NUMBER OF ATOMS", str(len(atoms)),
             "ITEM: BOX BOUNDS xy xz yz pp pp pp",
             f"{min(0.0, XY):g} {LX + max(0.0, XY):g} {XY:g}", f"0 {LY:g} 0", "-0.5 0.5 0",
             "ITEM: ATOMS id type x y radius"]
    lines += [f"{i + 1} {t} {x:.10g} {y:.10g} 0.5" for i, (t, x, y) in enumerate(atoms)]
    return "\n".join(lines) + "\n"


c = Checks()
with tempfile.TemporaryDirectory(prefix="wetagg-overlap-") as work:
    path = os.path.join(work, "d.dump")
    with open(path, "w") as fh:
        # frame 1: agglomerate pair 1-2 at distance 0.8 (depth 0.2), agglomerate 3 and
        # granular 4 at 0.4 (0.6); granular 5-6 at 0.1 (0.9: not counted)
        fh.write(frame(0, [(2, 2.0, 5.0), (2, 2.8, 5.0), (2, 6.0, 2.0), (1, 6.0, 2.4),
                           (1, 8.0, 8.0), (1, 8.1, 8.0)]))
        # frame 2: agglomerate 1 near the bottom and 2 near the top, 0.3 apart through the
        # tilted boundary: the image of 2 below is shifted by -(XY, LY), so put 2 at
        # (x1 + XY, LY - 0.3 + y1) with y1 = 0.1 (depth 0.7, beyond half)
        fh.write(frame(100, [(2, 4.0, 0.1), (2, 4.0 + XY, LY - 0.2), (1, 9.0, 5.0), (1, 0.5, 5.0)]))
    p = subprocess.run([sys.executable, SCRIPT, path], capture_output=True, text=True, timeout=60)
    rows = [line.split() for line in p.stdout.splitlines() if line and not line.startswith("#")]
    c.check(p.returncode == 0 and len(rows) == 2, f"two frames read ({p.returncode}: {p.stderr[-200:]})")
    if len(rows) == 2:
        step, aa, ax, half = rows[0]
        c.check(step == "0" and abs(float(aa) - 0.2) < 1e-9 and abs(float(ax) - 0.6) < 1e-9 and half == "0",
                f"frame 1: agglomerate pair 0.2, agglomerate-other 0.6, none beyond half ({rows[0]})")
        step, aa, ax, half = rows[1]
        # granular 3 and 4 are 1.5 apart through the x boundary: no overlap
        c.check(step == "100" and abs(float(aa) - 0.7) < 1e-9 and float(ax) == 0.0 and half == "1",
                f"frame 2: the pair across the tilted boundary at 0.7, counted beyond half ({rows[1]})")
    c.check("deepest over all frames: agglomerate pairs 0.7000, agglomerate-other 0.6000" in p.stdout,
            "summary line: the deepest of all frames")
    p = subprocess.run([sys.executable, SCRIPT, path, "--agg-type", "1"], capture_output=True, text=True,
                       timeout=60)
    c.check(p.returncode == 0 and "agglomerate pairs 0.9000" in p.stdout,
            "--agg-type 1: the granular pair 5-6 (0.9) is found")
c.finish()
