#!/usr/bin/env python3
"""The granular disks' virial in shells around the agglomerate, from in.radial's stress.dump
(tools/dev/probe/make_decks.py), f 0.02 against 0.01, means over seeds (run directories named
PREFIX-f<f>-s<seed>):
  /usr/bin/python3 radial_stress.py "PREFIX-*" DA     (DA: agglomerate diameter, box units)"""
import collections
import glob
import sys

import numpy as np

from stress_dump import frames, granular_shells, particle_diameter

edges = np.array([0, 1, 2, 3, 4, 6, 9, 13, 20, 40])    # diameters from the agglomerate's surface
res = collections.defaultdict(list)
for d in sorted(glob.glob(sys.argv[1])):
    f = d.split('-')[1]
    dp = particle_diameter(open(d + '/log.lammps').read())
    da = float(sys.argv[2])
    acc = np.zeros((len(edges) - 1, 2))
    cnt = np.zeros(len(edges) - 1)
    nfr = 0
    for step, lx, ly, xy, a in frames(d + '/stress.dump'):
        shell, P, S = granular_shells(a, lx, ly, xy, da, dp)
        idx = np.digitize(shell, edges) - 1
        for k in range(len(edges) - 1):
            m = idx == k
            acc[k, 0] += P[m].sum()
            acc[k, 1] += S[m].sum()
            cnt[k] += m.sum()
        nfr += 1
    res[f].append((acc / np.maximum(cnt, 1)[:, None], cnt / nfr))
for k in range(len(edges) - 1):
    a = np.mean([x[0][k] for x in res['f0.02']], axis=0)
    b = np.mean([x[0][k] for x in res['f0.01']], axis=0)
    n = np.mean([x[1][k] for x in res['f0.02']])
    print(f"shell {edges[k]:>3}-{edges[k+1]:<3} d  disks {n:7.1f}  P {a[0]:.4g} -> {b[0]:.4g} ({b[0]/a[0]:.3f})  "
          f"shear {a[1]:.4g} -> {b[1]:.4g} ({b[1]/a[1]:.3f})")
