#!/usr/bin/env python3
"""radial_stress.py resolved in time: the granular disks' mean per-disk pressure (x 1e4) in
shells around the agglomerate (in diameters from its surface), per unit strain, f 0.02 / f 0.01:
  /usr/bin/python3 radial_stress_time.py "PREFIX-*"     (in.radial runs, d_a 0.2)"""
import sys, numpy as np, glob, collections, re
import os
exec(open(os.path.join(os.path.dirname(os.path.abspath(__file__)), 'radial_stress.py')).read().split('edges=')[0])  # frames()
edges=np.array([0,2,4,7,10,14,19,25,33,45])
out=collections.defaultdict(lambda: collections.defaultdict(list))
for d in sorted(glob.glob(sys.argv[1])):
    f=d.split('-')[1]
    log=open(d+'/log.lammps').read()
    dp=float(re.findall(r'^WETAGG N.*d_p = (\S+)',log,re.M)[-1]); da=0.2
    # times of steps: from the dt lines is hard; use step -> time via thermo? approximate: time = step*dt_avg
    steps_time=[(int(a),float(b)) for a,b in re.findall(r'^PRESSNOW (\d+) (\S+)',log,re.M)]
    st=np.array(steps_time)
    for step,lx,ly,xy,a in frames(d+'/stress.dump'):
        t=np.interp(step, st[:,0], st[:,1]) if len(st) else 0
        tb=int(t)  # unit-time bin
        typ=a[:,1]; xs=a[:,2]; ys=a[:,3]; agg=typ==2
        cx=np.mean(xs[agg]); cy=np.mean(ys[agg])
        dsx=xs-cx; dsy=ys-cy; dsx-=np.round(dsx); dsy-=np.round(dsy)
        r=np.hypot(dsx*lx+dsy*xy, dsy*ly); shell=(r-da/2)/dp
        g=~agg; P=-(a[:,4]+a[:,5])/2
        idx=np.digitize(shell[g],edges)-1
        prof=[P[g][idx==k].mean() if np.any(idx==k) else 0 for k in range(len(edges)-1)]
        out[f][tb].append(prof)
for tb in range(1,5):
    a=np.mean(out['f0.02'][tb],axis=0); b=np.mean(out['f0.01'][tb],axis=0)
    print(f"t {tb}-{tb+1}: "+" ".join(f"{edges[k]}-{edges[k+1]}:{a[k]*1e4:.2f}/{b[k]*1e4:.2f}" for k in range(len(edges)-1)))
