"""fix binder/stokes and fix recenter/shear: conservation, exact relaxation, recentring,
MPI independence (bad input: test_bad_inputs.py). A cluster of disks (2D) or spheres (3D) held by a binder."""
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import PREAMBLE, SOURCE, Checks, run_ok, thermo  # noqa: E402

c = Checks()


def cluster_deck(dim=2, e="1.0", tau="0.02", extra="", run="run 400", box="block", shear=False):
    z = "-0.5 0.5" if dim == 2 else "-12 12"
    region = (f"region box prism -12 12 -12 12 {z} 0 0 0 units box" if box == "prism"
              else f"region box block -12 12 -12 12 {z} units box")
    lattice = "lattice sq 1.0 origin 0.5 0.5 0" if dim == 2 else "lattice sc 1.0 origin 0.5 0.5 0.5"
    shape = "region ball sphere 0 0 0 4.6 units box" if dim == 3 else "region ball sphere 0 0 0 5.6 units box"
    deform = "fix shear all deform 1 xy erate 0.5 remap v flip yes" if shear else ""
    return f"""{PREAMBLE}
units lj
dimension {dim}
atom_style sphere
boundary p p p
comm_modify vel yes
{region}
create_box 1 box
{shape}
{lattice}
create_atoms 1 region ball
set group all diameter 1.0
set group all mass 1.0
pair_style hard/overlap tolerance 1e-10 sweeps 1000  # collisions exact: the test is about the drag
pair_coeff * * {e}
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
velocity all create 1.0 5511 dist gaussian mom yes rot yes loop geom
velocity all set 0.3 -0.2 NULL sum yes
{deform}
fix drag all binder/stokes tau {tau}
{"fix 2d all enforce2d" if dim == 2 else ""}
compute unw all property/atom xu yu zu
variable Lz atom mass*(c_unw[1]*vy-c_unw[2]*vx)
variable Lx atom mass*(c_unw[2]*vz-c_unw[3]*vy)
compute L all reduce sum v_Lz v_Lx
compute p all reduce sum vx vy vz
compute coll all pair hard/overlap
timestep 0.01
{extra}
thermo_style custom step c_p[1] c_p[2] c_p[3] c_L[1] c_L[2] ke f_drag f_drag[2] c_coll[1]
thermo_modify format float %22.15e norm no
thermo 1
{run}
"""


for dim in (2, 3):
    for np_ in (1, 2):
        out, _ = run_ok(cluster_deck(dim=dim), nprocs=np_)
        rows = thermo(out)
        r0 = rows[0]
        keys = ["c_p[1]", "c_p[2]", "c_p[3]", "c_L[1]"] + (["c_L[2]"] if dim == 3 else [])
        drift = max(abs(r[k] - r0[k]) for r in rows for k in keys)
        ncoll = sum(r["c_coll[1]"] for r in rows)
        # e = 1: collisions keep the energy, so all that was lost went through the drag
        lost = r0["KinEng"] - rows[-1]["KinEng"]
        gap = abs(lost - rows[-1]["f_drag"]) / r0["KinEng"]
        c.check(drift < 1e-10 and ncoll > 0 and gap < 1e-9 and lost > 0.5 * r0["KinEng"],
                f"{dim}D {np_} ranks: momentum and angular momentum drift {drift:.1e} over {len(rows)} steps "
                f"with {ncoll:.0f} collisions; energy lost {lost:.4f} = dissipated {rows[-1]['f_drag']:.4f} "
                f"(gap {gap:.1e} of the initial)")

# 1 vs 2 ranks: same trajectory from the same data file (IDs from create_atoms depend on
# the rank count)
_, w0 = run_ok(cluster_deck(dim=2, e="0.0", run="write_data init.data"))
data = os.path.join(w0, "init.data")
run = f"""delete_atoms group all
read_data {data} add merge
dump d all custom 100 final.dump id x y vx vy
dump_modify d sort id format float %20.15g
run 100"""
_, w1 = run_ok(cluster_deck(dim=2, e="0.0", run=run))
_, w2 = run_ok(cluster_deck(dim=2, e="0.0", run=run), nprocs=2)


def dump(wd):
    lines = open(os.path.join(wd, "final.dump")).read().splitlines()
    start = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    return {int(l.split()[0]): [float(x) for x in l.split()[1:]] for l in lines[start + 1:]}


a, b = dump(w1), dump(w2)
d = max(abs(x - y) for i in a for x, y in zip(a[i], b[i]))
c.check(d < 1e-9, f"binder cluster, e = 0, 100 steps: 1 vs 2 ranks differ by {d:.1e}")

# an agglomerate straddling the periodic boundaries (moved to the box corner, wrapped in x
# and y) follows the same trajectory as the centred one, on 1 and 2 ranks (from the data
# file above, as IDs from create_atoms depend on the rank count)
track = f"""delete_atoms group all
read_data {data} add merge
"""
track_end = """dump d all custom 100 final.dump id xu yu vx vy
dump_modify d sort id format float %20.15g
run 100"""
_, wc = run_ok(cluster_deck(dim=2, e="0.0", run=track + track_end))
centred = dump(wc)
for np_ in (1, 2):
    _, ww = run_ok(cluster_deck(dim=2, e="0.0", run=track + "displace_atoms all move 12 12 0 units box\n" + track_end), nprocs=np_)
    wrapped = dump(ww)
    d = max(max(abs(wrapped[i][0] - 12 - centred[i][0]), abs(wrapped[i][1] - 12 - centred[i][1]),
                abs(wrapped[i][2] - centred[i][2]), abs(wrapped[i][3] - centred[i][3])) for i in centred)
    c.check(d < 1e-9, f"binder cluster across the periodic corner, {np_} ranks: differs from the centred "
            f"one by {d:.1e} after 100 steps")

# compute agglomerate against a direct computation from the positions, on 1 and 2 ranks,
# centred and wrapped across the periodic corner (the measures use unwrapped centres)
shape_run = """compute shape all agglomerate d0 1.0
thermo_style custom step c_shape[1] c_shape[4] c_shape[5] c_shape[7] c_shape[8] c_shape[9] c_shape[11]
thermo_modify format float %22.15e
dump p all custom 1 pos.dump id xu yu
run 0"""
for np_, shift in ((1, 0), (2, 0), (2, 12)):
    move = f"displace_atoms all move {shift} {shift} 0 units box\n" if shift else ""
    out, ws = run_ok(cluster_deck(dim=2, e="0.0", run=track + move + shape_run), nprocs=np_)
    got = thermo(out)[0]
    lines = open(os.path.join(ws, "pos.dump")).read().splitlines()
    pos = [list(map(float, l.split()[1:3])) for l in lines[lines.index("ITEM: ATOMS id xu yu") + 1:]]
    n = len(pos)
    cx, cy = sum(p[0] for p in pos) / n, sum(p[1] for p in pos) / n
    far = max(((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2) ** 0.5 for a in pos for b in pos) + 1.0
    sxx = sum((p[0] - cx) ** 2 for p in pos) / n
    syy = sum((p[1] - cy) ** 2 for p in pos) / n
    sxy = sum((p[0] - cx) * (p[1] - cy) for p in pos) / n
    root = (((sxx - syy) / 2) ** 2 + sxy ** 2) ** 0.5
    g1, g2 = ((sxx + syy) / 2 + root) ** 0.5, ((sxx + syy) / 2 - root) ** 0.5
    dev = max(abs(got["c_shape[1]"] - far), abs(got["c_shape[4]"] - cx), abs(got["c_shape[5]"] - cy),
              abs(got["c_shape[8]"] - g1), abs(got["c_shape[9]"] - g2), abs(got["c_shape[11]"] - g1 / g2))
    c.check(got["c_shape[7]"] == n and dev < 1e-9,
            f"compute agglomerate, {np_} ranks, shift {shift}: {n} disks, major axis {got['c_shape[1]']:.6f} "
            f"(direct {far:.6f}), gyration {g1:.6f} {g2:.6f}; largest deviation {dev:.1e}")

# without d0 the compute measures it at the first run's setup: the message comes before the
# thermo table (log parsers read the table unbroken) and E starts at exactly 1
d0_run = """compute shape all agglomerate
thermo_style custom step c_shape[1] c_shape[2]
thermo_modify format float %22.15e
run 3"""
out, _ = run_ok(cluster_deck(dim=2, e="0.0", run=d0_run))
lines = out.splitlines()
said = next(i for i, l in enumerate(lines) if "initial major axis d0 =" in l)
header = next(i for i, l in enumerate(lines) if l.split()[:2] == ["Step", "c_shape[1]"])
first = thermo(out)[0]
c.check(said < header and first["c_shape[2]"] == 1.0 and len(thermo(out)) == 4,
        f"compute agglomerate without d0: logged on line {said}, before the thermo header (line {header}); "
        f"E at step 0 = {first['c_shape[2]']:.15g}")

# group membership changing between runs: the binder first holds the disks within 3.5 of
# the centre (the others fly free and collide elastically), then also those within 4.6;
# the fix picks up the new group and its mass, the drag goes on dissipating, and the total
# momentum stays exact (angular momentum is not a check here: free disks also collide
# across the periodic boundaries)
grow = cluster_deck(dim=2, e="1.0", run="""group rest subtract all agg
fix free rest nve
run 200
unfix free
group agg region outer
group rest2 subtract all agg
fix free rest2 nve
thermo_style custom step c_p[1] c_p[2] ke f_drag f_drag[4] c_coll[1]
thermo_modify format float %22.15e norm no
run 200""").replace("fix drag all binder/stokes", """region inner sphere 0 0 0 3.5 units box
region outer sphere 0 0 0 4.6 units box
group agg region inner
fix drag agg binder/stokes""")
for np_ in (1, 2):
    out, _ = run_ok(grow, nprocs=np_)
    counts = [int(n) for n in re.findall(r"(\d+) atoms in group agg", out)]
    rows = thermo(out)
    first, second = rows[:201], rows[201:]
    drift = max(abs(r[k] - rows[0][k]) for r in rows for k in ("c_p[1]", "c_p[2]"))
    mass_ok = len(counts) == 2 and counts[1] > counts[0] and abs(second[0]["f_drag[4]"] - counts[1]) < 1e-12
    more = second[-1]["f_drag"] - first[-1]["f_drag"]
    c.check(mass_ok and drift < 1e-10 and more > 0.0,
            f"group grows between runs ({counts} atoms, {np_} ranks): group mass {second[0]['f_drag[4]']:g}, "
            f"momentum drift {drift:.1e}, drag dissipated {more:.4f} more in the second run")

# recentring in a Lees-Edwards box: the cluster's centre of mass sits at the box centre
rec = """fix centre all recenter/shear
compute cm all com
variable dx equal c_cm[1]-0.5*(xlo+xhi)
variable dy equal c_cm[2]-0.5*(ylo+yhi)
thermo_style custom step v_dx v_dy f_centre[1] f_centre[2]
thermo_modify format float %22.15e
thermo 10
run 500"""
for np_ in (1, 2):
    out, _ = run_ok(cluster_deck(dim=2, e="0.5", box="prism", shear=True, run=rec), nprocs=np_)
    rows = thermo(out)
    worst = max(max(abs(r["v_dx"]), abs(r["v_dy"])) for r in rows)
    moved = max(abs(r["f_centre[1]"]) + abs(r["f_centre[2]"]) for r in rows)
    c.check(worst < 1e-6 * 24 and moved > 1e-3,
            f"recenter/shear, {np_} ranks: centre of mass within {worst:.1e} of the box centre "
            f"(box 24) while the window moved by up to {moved:.3f}")


# restart: the binder's rotation count and the recentring's frame survive write/read_restart,
# and the continued run matches the uninterrupted one
first = """variable sx atom -0.3*y
variable sy atom 0.3*x
velocity all set v_sx v_sy NULL sum yes
fix centre all recenter/shear
run 200
write_restart agg.restart
dump d all custom 200 final.dump id x y vx vy
dump_modify d sort id format float %20.15g
thermo_style custom step f_drag[2] f_centre[1]
thermo_modify format float %22.15e
run 200"""
out1, wr = run_ok(cluster_deck(dim=2, e="0.5", box="prism", shear=True, run=first))
ref = dump(wr)
second = PREAMBLE + """
read_restart agg.restart
comm_modify vel yes
pair_style hard/overlap tolerance 1e-10 sweeps 1000
pair_coeff * * 0.5
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
fix shear all deform 1 xy erate 0.5 remap v flip yes
fix drag all binder/stokes tau 0.02
fix 2d all enforce2d
fix centre all recenter/shear
timestep 0.01
dump d all custom 200 final.dump id x y vx vy
dump_modify d sort id format float %20.15g
thermo_style custom step f_drag[2] f_centre[1]
thermo_modify format float %22.15e
run 200"""
out2, _ = run_ok(second, workdir=wr)
got = dump(wr)
d = max(abs(x - y) for i in ref for x, y in zip(ref[i], got[i]))
r1, r2 = thermo(out1)[-1], thermo(out2)[-1]
c.check(d < 1e-8 and abs(r1["f_drag[2]"]) > 0.05 and abs(r1["f_drag[2]"] - r2["f_drag[2]"]) < 1e-10 and abs(r1["f_centre[1]"] - r2["f_centre[1]"]) < 1e-10,
        f"restart of binder/stokes + recenter/shear: trajectories differ by {d:.1e}, rotations "
        f"{r1['f_drag[2]']:.6f} vs {r2['f_drag[2]']:.6f}, total shift {r1['f_centre[1]']:.6f} vs {r2['f_centre[1]']:.6f}")

# the 3D example runs: agglomerate held at the centre, round, turning clockwise
with open(os.path.join(SOURCE, "examples", "agglomerate-3d", "in.agglomerate-3d")) as fh:
    deck3 = fh.read()
out3, _ = run_ok(deck3, variables={"strain": 2})
m = re.search(r"WETAGG done time \S+ E (\S+) orientation \S+ aspect \S+ rotations (\S+) com (\S+) (\S+) (\S+)", out3)
E3, rot3 = float(m.group(1)), float(m.group(2))
off = max(abs(float(m.group(k)) - 8.0) for k in (3, 4, 5))
c.check(abs(E3 - 1.0) < 0.05 and rot3 < 0.0 and off < 1e-6,
        f"3D example, 2 strain units: E {E3:.4f}, rotations {rot3:.4f}, centre of mass off by {off:.1e}")


# pair_style hard/overlap separate: two overlapping binder-held disks at rest, astride the
# boundary between two ranks, are moved apart by the fraction of their overlap each step;
# unequal masses, centre of mass kept (the pair style acts in the setup of a run too, so
# thermo's step 0 already shows one separation)
def few_disks(ntypes, atoms):
    """A 2D box 24 x 24 with a few unit disks, given as (type, x, y); IDs in that order."""
    made = "\n".join(f"create_atoms {t} single {x} {y} 0 units box" for t, x, y in atoms)
    return f"""{PREAMBLE}
units lj
dimension 2
atom_style sphere
boundary p p p
comm_modify vel yes
atom_modify map array
region box block -12 12 -12 12 -0.5 0.5 units box
create_box {ntypes} box
{made}
set group all diameter 1.0
"""


pair_deck = few_disks(1, [(1, -0.45, 0.3), (1, 0.45, 0.3)]) + """set atom 1 mass 1.0
set atom 2 mass 3.0
pair_style hard/overlap separate 0.5
pair_coeff * * 0.0
neighbor 0.3 bin
fix drag all binder/stokes tau 0.02
fix 2d all enforce2d
variable gap equal 1.0-sqrt((x[2]-x[1])^2+(y[2]-y[1])^2)
variable xc equal (x[1]+3*x[2])/4
timestep 0.01
thermo_style custom step v_gap v_xc
thermo_modify format float %22.15e
thermo 1
run 2
"""
for np_ in (1, 2):
    rows = thermo(run_ok(pair_deck, nprocs=np_)[0])
    gaps, xcs = [r["v_gap"] for r in rows], [r["v_xc"] for r in rows]
    c.check(abs(gaps[0] - 0.05) < 1e-12 and abs(gaps[1] - 0.025) < 1e-12 and abs(gaps[2] - 0.0125) < 1e-12
            and max(abs(x - xcs[0]) for x in xcs) < 1e-14,
            f"separate 0.5 on {np_} rank(s): overlaps {gaps[0]:.6f} {gaps[1]:.6f} {gaps[2]:.6f} "
            f"(from 0.1: expected 0.05, 0.025, 0.0125), centre of mass moved {max(abs(x - xcs[0]) for x in xcs):.1e}")

# gyration orientation (c_shape[12]): a 9 x 3 block of disks turned by 30 degrees about a
# point off the origin, on 1 and 2 ranks, against the exact 30 and the direct computation
turn = math.radians(30.0)
block = [(1, round(2.0 + math.cos(turn) * a - math.sin(turn) * b, 12), round(-1.0 + math.sin(turn) * a + math.cos(turn) * b, 12))
         for a in range(-4, 5) for b in range(-1, 2)]
tilted = few_disks(1, block) + """set group all mass 1.0
compute shape all agglomerate d0 1.0
thermo_style custom step c_shape[3] c_shape[11] c_shape[12]
thermo_modify format float %22.15e
run 0
"""
for np_ in (1, 2):
    # a static measurement: no pair style is needed to run 0 steps
    got = thermo(run_ok(tilted.replace("compute shape", "pair_style zero 2.0\npair_coeff * *\ncompute shape"), nprocs=np_)[0])[0]
    cx, cy = sum(p[1] for p in block) / len(block), sum(p[2] for p in block) / len(block)
    sxx = sum((p[1] - cx) ** 2 for p in block)
    syy = sum((p[2] - cy) ** 2 for p in block)
    sxy = sum((p[1] - cx) * (p[2] - cy) for p in block)
    direct = math.degrees(0.5 * math.atan2(2 * sxy, sxx - syy)) % 180.0
    c.check(abs(got["c_shape[12]"] - 30.0) < 1e-9 and abs(got["c_shape[12]"] - direct) < 1e-9,
            f"gyration orientation of a 9 x 3 block turned by 30 deg, {np_} rank(s): {got['c_shape[12]']:.12f} "
            f"(direct {direct:.12f}); aspect ratio {got['c_shape[11]']:.6f}")

# capture: a dry disk that overlaps two binder disks joins the agglomerate (type 2, the
# binder's group, out of the dry integrator's group, image flags of the agglomerate's side),
# one that overlaps a single binder disk does not; total momentum is kept. Astride the
# boundary between two ranks; a second run would fail if the dry integrator still held it.
CAPTURE_STYLES = """pair_style hard/overlap
pair_coeff * * 0.0
neighbor 0.3 bin
fix drag wet binder/stokes tau 0.02 capture 2 2
fix move dry nve
fix 2d all enforce2d
"""
capture_deck = few_disks(2, [(2, -0.45, 0.0), (2, 0.45, 0.0), (2, 3.9, 0.0), (1, 0.0, 0.8), (1, 3.0, 0.0)]) + """set group all mass 1.0
set atom 4 image 3 -2 0
set atom 4 vx 0.2 vy -0.1
set atom 5 vx 0.1
group wet type 2
group dry type 1
""" + CAPTURE_STYLES + """compute p all reduce sum vx vy
variable nwet equal count(wet)
variable ndry equal count(dry)
compute shape wet agglomerate d0 1.0
timestep 0.01
thermo_style custom step c_p[1] c_p[2] v_nwet v_ndry f_drag[5] c_shape[1]
thermo_modify format float %22.15e norm no
thermo 1
run 3
run 2
write_restart cap.restart
"""
for np_ in (1, 2):
    out, wcap = run_ok(capture_deck, nprocs=np_)
    rows = thermo(out)
    end = rows[-1]
    drift = max(abs(r[k] - rows[0][k]) for r in rows for k in ("c_p[1]", "c_p[2]"))
    c.check(end["v_nwet"] == 4 and end["v_ndry"] == 1 and end["f_drag[5]"] == 1 and drift < 1e-14
            and abs(end["c_shape[1]"] - 5.35) < 0.01,
            f"capture 2 on {np_} rank(s): binder group {end['v_nwet']:.0f} (from 3), dry {end['v_ndry']:.0f} "
            f"(from 2), captured {end['f_drag[5]']:.0f}; major axis {end['c_shape[1]']:.4f} in unwrapped "
            f"coordinates (5.35 if the captured disk, image flags 3 -2 before, joined on the cluster's "
            f"side); momentum drift {drift:.1e}")
# restart keeps the captured disk's type and group and the fix's count
reread = PREAMBLE + """
read_restart cap.restart
comm_modify vel yes
""" + CAPTURE_STYLES + """group t2 type 2
variable nwet equal count(wet)
variable nt2 equal count(t2)
thermo_style custom step f_drag[5] v_nwet v_nt2
run 1
"""
r = thermo(run_ok(reread, workdir=wcap)[0])[-1]
c.check(r["f_drag[5]"] == 1 and r["v_nwet"] == 4 and r["v_nt2"] == 4,
        f"capture after restart: count {r['f_drag[5]']:.0f}, binder group {r['v_nwet']:.0f}, type 2 {r['v_nt2']:.0f}")

# bad input: tests/deck/test_bad_inputs.py
c.finish()
