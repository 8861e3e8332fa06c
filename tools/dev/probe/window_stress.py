#!/usr/bin/env python3
"""Window averages of the PRESSNOW lines written by tools/dev/probe/make_decks.py's decks, f 0.02
against 0.01, means over seeds (run directories named PREFIX-f<f>-s<seed>):
  python3 window_stress.py "PREFIX-*" 1:5 5:10"""
import glob,sys
import statistics as st
pat=sys.argv[1]; wins=[tuple(map(float,w.split(':'))) for w in sys.argv[2:]]
res={}
for d in sorted(glob.glob(pat)):
    rows=[l.split() for l in open(d+'/log.lammps') if l.startswith('PRESSNOW ')]
    rows=[(int(r[1]),float(r[2]))+tuple(map(float,r[3:7])) for r in rows if not r[1].startswith('$')]
    def window(t0,t1):
        a=min(rows,key=lambda r:abs(r[1]-t0)); b=min(rows,key=lambda r:abs(r[1]-t1))
        return [ (b[2+k]*b[0]-a[2+k]*a[0])/(b[0]-a[0]) for k in range(4)]
    f=d.split('-')[1]
    for w in wins: res.setdefault((f,w),[]).append(window(*w))
for w in wins:
    a=res[('f0.02',w)]; b=res[('f0.01',w)]
    ma=[st.mean(x[k] for x in a) for k in range(4)]; mb=[st.mean(x[k] for x in b) for k in range(4)]
    sa=[st.stdev(x[k] for x in a)/len(a)**.5 for k in range(4)]
    print(pat,w,'f0.02',' '.join('%.4g±%.2g'%(m,s) for m,s in zip(ma,sa)),'| f0.01',' '.join('%.4g'%x for x in mb),'| ratio xx yy xy T',' '.join('%.3f'%(mb[k]/ma[k]) for k in range(4)))
