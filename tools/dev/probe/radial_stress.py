#!/usr/bin/env python3
"""The granular disks' virial in shells around the agglomerate, from in.radial's stress.dump
(tools/dev/probe/make_decks.py), f 0.02 against 0.01, means over seeds (run directories named
PREFIX-f<f>-s<seed>):
  /usr/bin/python3 radial_stress.py "PREFIX-*" DA     (DA: agglomerate diameter, box units)"""
import sys, numpy as np, glob, collections
def frames(path):
    with open(path) as fh:
        while True:
            line=fh.readline()
            if not line: return
            assert line.startswith('ITEM: TIMESTEP'); step=int(fh.readline())
            fh.readline(); n=int(fh.readline())
            hdr=fh.readline(); b=[list(map(float,fh.readline().split())) for _ in range(3)]
            xy=b[0][2] if len(b[0])>2 else 0.0
            xlo_b,xhi_b=b[0][0],b[0][1]; ylo,yhi=b[1][0],b[1][1]
            xlo=xlo_b-min(0,xy); xhi=xhi_b-max(0,xy)
            fh.readline()
            a=np.loadtxt([fh.readline() for _ in range(n)])
            yield step,xhi-xlo,yhi-ylo,xy,a
edges=np.array([0,1,2,3,4,6,9,13,20,40])  # in d beyond the agglomerate surface... computed later
res=collections.defaultdict(list)
for d in sorted(glob.glob(sys.argv[1])):
    f=d.split('-')[1]
    log=open(d+'/log.lammps').read()
    import re
    dp=float(re.findall(r'^WETAGG N.*d_p = (\S+)',log,re.M)[-1]); 
    da=float(sys.argv[2])
    acc=None; cnt=None; nfr=0
    for step,lx,ly,xy,a in frames(d+'/stress.dump'):
        typ=a[:,1]; xs=a[:,2]; ys=a[:,3]
        agg=typ==2
        cx=np.mean(xs[agg]); cy=np.mean(ys[agg])
        dsx=xs-cx; dsy=ys-cy; dsx-=np.round(dsx); dsy-=np.round(dsy)
        dx=dsx*lx+dsy*xy; dy=dsy*ly
        r=np.hypot(dx,dy)
        shell=(r-da/2)/dp
        g=~agg
        P=-(a[:,4]+a[:,5])/2; S=-a[:,6]
        idx=np.digitize(shell[g],edges)-1
        ok=(idx>=0)&(idx<len(edges)-1)
        if acc is None: acc=np.zeros((len(edges)-1,2)); cnt=np.zeros(len(edges)-1)
        for k in range(len(edges)-1):
            m=idx==k
            acc[k,0]+=P[g][m].sum(); acc[k,1]+=S[g][m].sum(); cnt[k]+=m.sum()
        nfr+=1
    res[f].append((acc/np.maximum(cnt,1)[:,None], cnt/nfr))
for k in range(len(edges)-1):
    a=np.mean([x[0][k] for x in res['f0.02']],axis=0); b=np.mean([x[0][k] for x in res['f0.01']],axis=0)
    n=np.mean([x[1][k] for x in res['f0.02']])
    print(f"shell {edges[k]:>3}-{edges[k+1]:<3} d  disks {n:7.1f}  P {a[0]:.4g} -> {b[0]:.4g} ({b[0]/a[0]:.3f})  shear {a[1]:.4g} -> {b[1]:.4g} ({b[1]/a[1]:.3f})")
