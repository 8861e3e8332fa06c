"""Reading in.radial's stress.dump (tools/dev/probe/make_decks.py): the frames, and each
granular disk's distance from the agglomerate's surface with its pressure and shear virial."""
import os
import re
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
import overlap_depth  # noqa: E402


def frames(path):
    """Yields (step, lx, ly, xy, rows) per frame; rows: id type xs ys sxx syy sxy (the
    dump's columns, read by tools/overlap_depth.py's reader)."""
    for step, lo, hi, tilt, cols in overlap_depth.frames(path):
        rows = np.column_stack([cols[c] for c in cols])
        yield step, hi[0] - lo[0], hi[1] - lo[1], tilt[0], rows


def particle_diameter(log_text):
    return float(re.findall(r'^WETAGG N.*d_p = (\S+)', log_text, re.M)[-1])


def granular_shells(rows, lx, ly, xy, da, dp):
    """Granular disks' distance from the agglomerate's surface (in d_p, minimum image about
    the agglomerate's centre), pressure and shear virial: three arrays."""
    agg = rows[:, 1] == 2
    xs, ys = rows[:, 2], rows[:, 3]
    dsx, dsy = xs - np.mean(xs[agg]), ys - np.mean(ys[agg])
    dsx -= np.round(dsx)
    dsy -= np.round(dsy)
    shell = (np.hypot(dsx * lx + dsy * xy, dsy * ly) - da / 2) / dp
    g = ~agg
    return shell[g], (-(rows[:, 4] + rows[:, 5]) / 2)[g], (-rows[:, 6])[g]
