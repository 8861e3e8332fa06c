#!/usr/bin/env python3
"""Deepest overlaps per frame of a LAMMPS dump, as a fraction of the contact distance.

    python3 tools/overlap_depth.py DUMP [--agg-type T ...] [--every N]

DUMP: a text dump with the columns id, type, x, y (z optional) and radius, e.g.
`dump d all custom 100 all.dump id type x y radius` (an orthogonal or triclinic, e.g.
Lees-Edwards-sheared, periodic box; pairs are taken with their nearest periodic image).
For each frame (every N-th) it prints the step, the deepest overlap
(a_i + a_j - r)/(a_i + a_j) between two atoms of the agglomerate's types (--agg-type,
default 2), the deepest between an agglomerate atom and another, and the number of
agglomerate pairs overlapping by more than half. It reads the whole file frame by frame;
nothing is kept between frames. Needs numpy and scipy (Debian: python3-numpy,
python3-scipy; when the python3 first on PATH lacks them it restarts under /usr/bin/python3).
"""
import argparse
import os
import sys

try:
    import numpy as np
    from scipy.spatial import cKDTree
except ImportError:
    # a python3 first on PATH (pyenv, a virtualenv) often lacks Debian's packages: use the
    # system interpreter, once (the variable stops a loop if that one lacks them too)
    if os.path.exists("/usr/bin/python3") and not os.environ.get("WETAGG_OVERLAP_REEXEC"):
        os.environ["WETAGG_OVERLAP_REEXEC"] = "1"
        os.execv("/usr/bin/python3", ["/usr/bin/python3", os.path.abspath(sys.argv[0])] + sys.argv[1:])
    raise SystemExit("ERROR: overlap_depth.py needs numpy and scipy "
                     "(apt-get install python3-numpy python3-scipy)")


def frames(path):
    with open(path) as fh:
        while True:
            line = fh.readline()
            if not line:
                return
            if not line.startswith("ITEM: TIMESTEP"):
                continue
            step = int(fh.readline())
            fh.readline()
            natoms = int(fh.readline())
            bounds = fh.readline().split()
            lims = [fh.readline().split() for _ in range(3)]
            tilt = [0.0, 0.0, 0.0]
            if "xy" in bounds:
                tilt = [float(l[2]) for l in lims]
            lo = np.array([float(l[0]) for l in lims])
            hi = np.array([float(l[1]) for l in lims])
            # a triclinic dump gives the bounding box: recover the box itself
            xy, xz, yz = tilt
            lo[0] -= min(0.0, xy, xz, xy + xz)
            hi[0] -= max(0.0, xy, xz, xy + xz)
            lo[1] -= min(0.0, yz)
            hi[1] -= max(0.0, yz)
            cols = fh.readline().split()[2:]
            data = np.loadtxt([fh.readline() for _ in range(natoms)], ndmin=2)
            yield step, lo, hi, tilt, {c: data[:, k] for k, c in enumerate(cols)}


def depths(lo, hi, tilt, atoms, agg_types):
    pos = np.column_stack([atoms["x"], atoms["y"], atoms.get("z", np.zeros_like(atoms["x"]))])
    radius = atoms["radius"]
    agg = np.isin(atoms["type"].astype(int), agg_types)
    L = hi - lo
    a = np.array([L[0], 0.0, 0.0])
    b = np.array([tilt[0], L[1], 0.0])
    has_z = "z" in atoms and L[2] > 2.0 * radius.max()
    c = np.array([tilt[1], tilt[2], L[2]])
    shifts = [i * a + j * b + k * c for i in (-1, 0, 1) for j in (-1, 0, 1)
              for k in ((-1, 0, 1) if has_z else (0,))]
    n = len(radius)
    images = np.vstack([pos + s for s in shifts])
    owner = np.tile(np.arange(n), len(shifts))
    tree = cKDTree(images)
    reach = 2.0 * radius.max()
    # pairs of an atom with any image of another within reach
    origin = pos
    hits = tree.query_ball_point(origin, reach)
    deep_aa = deep_ax = 0.0
    half = set()
    for i, lst in enumerate(hits):
        if not agg[i]:
            continue
        for m in lst:
            j = owner[m]
            if j == i:
                continue
            r = np.linalg.norm(images[m] - origin[i])
            s = radius[i] + radius[j]
            depth = (s - r) / s
            if depth <= 0.0:
                continue
            if agg[j]:
                deep_aa = max(deep_aa, depth)
                if depth > 0.5:
                    half.add((min(i, j), max(i, j)))
            else:
                deep_ax = max(deep_ax, depth)
    return deep_aa, deep_ax, len(half)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dump")
    ap.add_argument("--agg-type", type=int, nargs="+", default=[2])
    ap.add_argument("--every", type=int, default=1)
    args = ap.parse_args()
    print("# step  deepest_agg_agg  deepest_agg_other  agg_pairs_over_half")
    worst = [0.0, 0.0]
    for k, (step, lo, hi, tilt, atoms) in enumerate(frames(args.dump)):
        if k % args.every:
            continue
        aa, ax, nhalf = depths(lo, hi, tilt, atoms, args.agg_type)
        worst = [max(worst[0], aa), max(worst[1], ax)]
        print(f"{step} {aa:.4f} {ax:.4f} {nhalf}")
        sys.stdout.flush()
    print(f"# deepest over all frames: agglomerate pairs {worst[0]:.4f}, agglomerate-other {worst[1]:.4f}")


if __name__ == "__main__":
    main()
