"""Reading in.radial's stress.dump (tools/dev/probe/make_decks.py): the frames, and each
granular disk's distance from the agglomerate's surface with its pressure and shear virial."""
import re

import numpy as np


def frames(path):
    """Yields (step, lx, ly, xy, rows) per frame; rows: id type xs ys sxx syy sxy."""
    with open(path) as fh:
        while True:
            line = fh.readline()
            if not line:
                return
            assert line.startswith('ITEM: TIMESTEP')
            step = int(fh.readline())
            fh.readline()
            n = int(fh.readline())
            fh.readline()
            b = [list(map(float, fh.readline().split())) for _ in range(3)]
            xy = b[0][2] if len(b[0]) > 2 else 0.0
            xlo, xhi = b[0][0] - min(0, xy), b[0][1] - max(0, xy)
            fh.readline()
            yield step, xhi - xlo, b[1][1] - b[1][0], xy, np.loadtxt([fh.readline() for _ in range(n)])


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
