#!/usr/bin/env python3
"""Mean normalised stresses of a hopkins-louge run, with block-average standard errors.

  python3 analyze.py hl.stress.dat [--discard 20] [--nu 0.5]

The stress file is written by the deck's fix ave/time: step, time, tilt, kinetic pxx,
pyy, pxy, collisional pxx, pyy, pxy (LAMMPS pressure: compressive positive). Stresses are
normalised by rho_p d^2 shear_rate^2 with rho_p = m/(pi d^2/4), i.e. multiplied by pi/4
in the deck's units (m = d = shear rate = 1)."""
import argparse
import math

NAMES = ("kin t11", "kin t12", "kin t22", "col t11", "col t12", "col t22")
COLUMNS = (3, 5, 4, 6, 8, 7)    # kin xx, xy, yy, coll xx, xy, yy in the stress file
NORM = math.pi / 4
HL = {0.3: (1.605, -0.420, 1.374, 1.522, -0.358, 1.447),
      0.5: (1.201, -0.264, 1.119, 3.500, -0.973, 3.415),
      0.6: (1.222, -0.222, 1.166, 6.352, -1.829, 6.233)}


def mean_stresses(path, discard, nblock=10):
    """[(mean, standard error)] for NAMES, over windows with time >= discard."""
    rows = [list(map(float, l.split())) for l in open(path) if l.strip() and not l.startswith("#")]
    rows = [r for r in rows if r[1] >= discard]
    if len(rows) < nblock:
        raise ValueError(f"{path}: only {len(rows)} windows after time {discard}")
    out = []
    size = len(rows) // nblock
    for col in COLUMNS:
        vals = [r[col] * NORM for r in rows]
        blocks = [sum(vals[i * size:(i + 1) * size]) / size for i in range(nblock)]
        m = sum(blocks) / nblock
        out.append((m, math.sqrt(sum((b - m) ** 2 for b in blocks) / (nblock - 1) / nblock)))
    return out, len(rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("stress_file")
    ap.add_argument("--discard", type=float, default=20.0)
    ap.add_argument("--nu", type=float, default=None, help="print Hopkins & Louge's values beside")
    a = ap.parse_args()
    res, n = mean_stresses(a.stress_file, a.discard)
    ref = HL.get(a.nu)
    print(f"{n} windows after strain {a.discard:g}; stresses / (rho_p d^2 rate^2)")
    for k, (name, (m, e)) in enumerate(zip(NAMES, res)):
        extra = f"   H&L {ref[k]:7.3f}  ({100*(m-ref[k])/abs(ref[k]):+5.1f} %)" if ref else ""
        print(f"  {name}: {m:7.3f} +- {e:.3f}{extra}")


if __name__ == "__main__":
    main()
