#!/usr/bin/env python3
"""radial_stress.py resolved in time: the granular disks' mean per-disk pressure (x 1e4) in
shells around the agglomerate (in diameters from its surface), per unit strain, f 0.02 / f 0.01:
  /usr/bin/python3 radial_stress_time.py "PREFIX-*"     (in.radial runs, d_a 0.2)"""
import collections
import glob
import re
import sys

import numpy as np

from stress_dump import frames, granular_shells, particle_diameter

edges = np.array([0, 2, 4, 7, 10, 14, 19, 25, 33, 45])
out = collections.defaultdict(lambda: collections.defaultdict(list))
for d in sorted(glob.glob(sys.argv[1])):
    f = d.split('-')[1]
    log = open(d + '/log.lammps').read()
    dp = particle_diameter(log)
    # each frame's time, interpolated from the steps and times of the PRESSNOW lines
    st = np.array([(int(a), float(b)) for a, b in re.findall(r'^PRESSNOW (\d+) (\S+)', log, re.M)])
    for step, lx, ly, xy, a in frames(d + '/stress.dump'):
        tb = int(np.interp(step, st[:, 0], st[:, 1]))    # unit-strain bin
        shell, P, _ = granular_shells(a, lx, ly, xy, 0.2, dp)
        idx = np.digitize(shell, edges) - 1
        out[f][tb].append([P[idx == k].mean() if np.any(idx == k) else 0 for k in range(len(edges) - 1)])
for tb in range(1, 5):
    a = np.mean(out['f0.02'][tb], axis=0)
    b = np.mean(out['f0.01'][tb], axis=0)
    print(f"t {tb}-{tb+1}: " + " ".join(f"{edges[k]}-{edges[k+1]}:{a[k]*1e4:.2f}/{b[k]*1e4:.2f}"
                                        for k in range(len(edges) - 1)))
