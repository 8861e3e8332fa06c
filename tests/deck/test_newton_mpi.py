"""Newton on and off give the same trajectory; 1 and 2 ranks give the same trajectory
for the first steps and the same stresses within statistical error."""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import Checks, gas_deck, read_dump, run_ok, thermo  # noqa: E402

c = Checks()


# the initial state is written once, so atom IDs and velocities do not depend on the ranks
_, init_dir = run_ok(gas_deck(nx=24, ny=24, spacing=1.2, deform=True, e="0.8", run="write_data init.data"))
DATA = os.path.join(init_dir, "init.data")


def trajectory(newton, nprocs, steps):
    run = f"""dump d all custom {steps} final.dump id x y vx vy
dump_modify d sort id format float %20.15g
run {steps}
"""
    deck = gas_deck(newton=newton, deform=True, e="0.8", dt=0.01, run=run, data=DATA)
    _, wd = run_ok(deck, nprocs=nprocs)
    return read_dump(os.path.join(wd, "final.dump"))[1]


def max_diff(a, b):
    return max(abs(x - y) for i in a for x, y in zip(a[i], b[i]))


on = trajectory("on", 1, 300)
off = trajectory("off", 1, 300)
d = max_diff(on, off)
c.check(d < 1e-10, f"newton on vs off, 576 sheared disks, 300 steps: max difference {d:.2e}")

one = trajectory("on", 1, 40)
two = trajectory("on", 2, 40)
d = max_diff(one, two)
c.check(d < 1e-10, f"1 vs 2 ranks, first 40 steps: max difference {d:.2e}")
d3 = max_diff(one, trajectory("off", 3, 40))
c.check(d3 < 1e-10, f"1 vs 3 ranks (newton off), first 40 steps: max difference {d3:.2e}")


# stresses over a longer run: block averages, compared within 3.5 combined standard errors
def stresses(nprocs):
    run = """compute tdef all temp/deform
compute pk all pressure tdef ke
compute pc all pressure NULL virial
fix avg all ave/time 5 40 200 c_pk[1] c_pk[2] c_pk[4] c_pc[1] c_pc[2] c_pc[4]
thermo_style custom step f_avg[1] f_avg[2] f_avg[3] f_avg[4] f_avg[5] f_avg[6]
thermo 200
run 8000
"""
    deck = gas_deck(nx=30, ny=30, spacing=1.2, deform=True, e="0.8", dt=0.01, run=run)
    out, _ = run_ok(deck, nprocs=nprocs)
    rows = thermo(out)[6:]    # drop the first 12 strain units
    keys = ["f_avg[%d]" % k for k in range(1, 7)]
    res = []
    for k in keys:
        vals = [r[k] for r in rows]
        # blocks of 5 outputs (10 strain units... here 10 time units) against correlation
        blocks = [sum(vals[i:i + 5]) / 5 for i in range(0, len(vals) - 4, 5)]
        mean = sum(blocks) / len(blocks)
        var = sum((b - mean) ** 2 for b in blocks) / (len(blocks) - 1)
        res.append((mean, math.sqrt(var / len(blocks))))
    return res


# the per-atom collisional stress (compute stress/atom) sums to the global virial
peratom = """compute sa all stress/atom NULL virial
compute sasum all reduce sum c_sa[1] c_sa[2] c_sa[4]
compute pc all pressure NULL virial
variable vol equal vol
variable rxx equal -c_sasum[1]/(c_pc[1]*v_vol+1e-300)
variable ryy equal -c_sasum[2]/(c_pc[2]*v_vol+1e-300)
variable rxy equal -c_sasum[3]/(c_pc[4]*v_vol-1e-300)
thermo_style custom step c_pc[1] v_rxx v_ryy v_rxy
thermo_modify format float %20.15g
thermo 50
run 300"""
for newton in ("on", "off"):
    for np_ in (1, 2):
        out, _ = run_ok(gas_deck(nx=24, ny=24, spacing=1.2, newton=newton, deform=True, e="0.8", run=peratom),
                        nprocs=np_)
        rows = [r for r in thermo(out) if r["c_pc[1]"] != 0.0]
        worst = max(abs(r[k] - 1.0) for r in rows for k in ("v_rxx", "v_ryy", "v_rxy"))
        c.check(len(rows) > 3 and worst < 1e-9,
                f"compute stress/atom sums to the pair virial (newton {newton}, {np_} ranks): worst ratio error {worst:.1e}")

s1, s2 = stresses(1), stresses(2)
names = ["kin xx", "kin yy", "kin xy", "coll xx", "coll yy", "coll xy"]
for n, (m1, e1), (m2, e2) in zip(names, s1, s2):
    z = abs(m1 - m2) / math.sqrt(e1 ** 2 + e2 ** 2 + 1e-30)
    c.check(z < 3.5, f"stress {n}: 1 rank {m1:.4f} +- {e1:.4f}, 2 ranks {m2:.4f} +- {e2:.4f} ({z:.1f} sigma)")
c.finish()
