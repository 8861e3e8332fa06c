"""The Lees-Edwards images across a time-step change. Fix deform sets the box at the end of
each step, so during a step the images lag the shear by h_rate x dt; pair hard/overlap's
internal WETAGG/FLIPGUARD fix moves the atoms by the affine map of the change of that lag
when a run starts with a new dt, so a pair across the sheared boundary does not jump by
ly x shear rate x (change of dt). Measured here through the overlap that the pair style
itself sees (compute pair hard/overlap, element 7) for two disks that overlap across the
boundary and separate slowly, against the exact positions: with the correction, without
it (what stock LAMMPS's images would give), on 1 and 2 ranks, and after a restart."""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import PREAMBLE, Checks, run_lmp, thermo  # noqa: E402

c = Checks()
L, RATE, YA, YB = 20.0, 0.5, 19.6, 0.3    # box, shear rate, heights of the two disks
HR = RATE * L                              # h_rate of the tilt
DX0 = math.sqrt(0.9 ** 2 - (L + YB - YA) ** 2)    # B's image starts 0.9 from A: overlap 0.1
XA0, XB0 = 10.0, 10.0 + DX0
VA, VB = RATE * YA, RATE * YB              # the streaming profile (zero at the bottom)
DT1, N1, DT2, N2 = 0.01, 20, 0.02, 20

# the integrators, the shear and the output: the same in a run from a restart
STYLES = f"""comm_modify vel yes
neighbor 0.5 bin
neigh_modify delay 0 every 1 check yes
fix move all nve
fix shear all deform 1 xy erate {RATE} remap v
fix 2d all enforce2d
compute coll all pair hard/overlap
thermo_style custom step c_coll[1] c_coll[7]
thermo_modify norm no format float %.15g
thermo 1
"""
BOX = f"""units lj
dimension 2
atom_style sphere
boundary p p p
region box prism 0 {L} 0 {L} -0.5 0.5 0 0 0
"""
body = BOX + f"""create_box 1 box
create_atoms 1 single {XA0} {YA} 0.0
create_atoms 1 single {XB0} {YB} 0.0
set type 1 diameter 1.0
set type 1 mass 1.0
group a id 1
group b id 2
velocity a set {VA} 0.0 0.0
velocity b set {VB} 0.0 0.0
pair_style hard/overlap
pair_coeff * * 0.5
""" + STYLES


def expected(corrected):
    """Overlap (of the contact distance 1) that the pair style sees on each step of both runs."""
    out = {}
    xa, xb = XA0, XB0
    for step in range(1, N1 + 1):
        t = step * DT1
        # positions at t, images in the box of the step before: tilt HR (t - dt)
        dx = (xa + VA * t) - (xb + VB * t + HR * (t - DT1))
        out[step] = 1.0 - math.hypot(dx, YA - (YB + L))
    t1 = N1 * DT1
    xa, xb = xa + VA * t1, xb + VB * t1
    if corrected:
        change = DT2 - DT1
        xa -= change * HR * (YA / L - 0.5)
        xb -= change * HR * (YB / L - 0.5)
    for m in range(1, N2 + 1):
        t = t1 + m * DT2
        dx = (xa + VA * (t - t1)) - (xb + VB * (t - t1) + HR * (t - DT2))
        out[N1 + m] = 1.0 - math.hypot(dx, YA - (YB + L))
    return out


def seen(out):
    """Step -> element 7 for the steps that solved (not the setup rows); no collision."""
    rows = thermo(out)
    collisions = sum(r["c_coll[1]"] for r in rows)
    values = {}
    for r in rows:
        values.setdefault(int(r["Step"]), []).append(r["c_coll[7]"])
    # a step printed twice is the end of one run and the setup of the next (0: no solve)
    return {s: max(v) for s, v in values.items() if s > 0}, collisions


fixed, free = expected(True), expected(False)
jump_free = free[N1 + 1] - fixed[N1 + 1]
for np_ in (1, 2):
    deck = PREAMBLE + body + f"timestep {DT1}\nrun {N1}\ntimestep {DT2}\nrun {N2}\n"
    rc, out, _ = run_lmp(deck, nprocs=np_, timeout=300)
    got, ncoll = seen(out)
    worst = max(abs(got.get(s, -1.0) - fixed[s]) for s in fixed) if rc == 0 else float("inf")
    c.check(rc == 0 and ncoll == 0 and len(got) == N1 + N2 and worst < 1e-9,
            f"{np_} rank(s): the overlap seen across the boundary follows the corrected images on "
            f"all {N1 + N2} steps (worst {worst:.1e}; step {N1 + 1}: {got.get(N1 + 1, -1):.6f}, "
            f"uncorrected images would give {free[N1 + 1]:.6f}, a jump of {jump_free:+.4f}; the step "
            f"before: {got.get(N1, -1):.6f})")

# a restart between the runs: the guard's last dt is in the restart file, so the new run
# with the larger dt moves the atoms as the uninterrupted one does
first = PREAMBLE + body + f"timestep {DT1}\nrun {N1}\nwrite_restart seam.restart\n"
rc1, out1, wd = run_lmp(first, timeout=300)
second = PREAMBLE + "read_restart seam.restart\n" + STYLES + f"timestep {DT2}\nrun {N2}\n"
rc2, out2, _ = run_lmp(second, workdir=wd, timeout=300)
got, _ = seen(out2)
worst = max(abs(got.get(s, -1.0) - fixed[s]) for s in range(N1 + 1, N1 + N2 + 1)) if rc1 == rc2 == 0 else float("inf")
c.check(rc1 == 0 and rc2 == 0 and worst < 1e-9,
        f"run, write_restart, read_restart, run with the new dt: same corrected images (worst {worst:.1e})")

# particles held by a binder move as a body: a 2 x 2 cluster of touching disks under fix
# binder/stokes, off the box centre, keeps its shape to round-off through the dt change,
# and its centre of mass moves by the map at the centre; a free disk by the map at its
# own position (positions read at the end of the first run and after one step of the
# next; a 'run 0' in between, as the Table 2 deck's snapshots do, must not use up the
# change: fix deform reports no rate in a run of no steps)
cluster = BOX + f"""create_box 2 box
create_atoms 1 single 3.0 3.0 0.0
create_atoms 2 single 12.0 15.0 0.0
create_atoms 2 single 13.0 15.0 0.0
create_atoms 2 single 12.0 16.0 0.0
create_atoms 2 single 13.0 16.0 0.0
set group all diameter 1.0
set group all mass 1.0
group gran type 1
group agg type 2
velocity gran set {RATE * 3.0} 0.0 0.0
velocity agg set {RATE * 15.5} 0.0 0.0
pair_style hard/overlap
pair_coeff * * 0.5
comm_modify vel yes
neighbor 0.5 bin
neigh_modify delay 0 every 1 check yes
fix move gran nve
fix drag agg binder/stokes tau 0.05
fix shear all deform 1 xy erate {RATE} remap v
fix 2d all enforce2d
timestep {DT1}
run {N1}
write_dump all custom before.txt id x y modify sort id format float %.17g
timestep {DT2}
run 0
run 1
write_dump all custom after.txt id x y modify sort id format float %.17g
"""


def positions(path):
    with open(path) as fh:
        lines = fh.read().splitlines()
    start = lines.index(next(l for l in lines if l.startswith("ITEM: ATOMS"))) + 1
    return {int(w[0]): (float(w[1]), float(w[2])) for w in (l.split() for l in lines[start:])}


for np_ in (1, 2):
    rc, out, wd = run_lmp(PREAMBLE + cluster, nprocs=np_, timeout=300)
    if rc != 0:
        print(out[-2000:])
        c.check(False, f"binder-held cluster through a dt change ({np_} rank(s)): run failed ({rc})")
        continue
    before, after = positions(os.path.join(wd, "before.txt")), positions(os.path.join(wd, "after.txt"))
    members = (2, 3, 4, 5)
    shape = max(abs(math.dist(before[i], before[j]) - math.dist(after[i], after[j]))
                for i in members for j in members if i < j)
    com_b = [sum(before[i][k] for i in members) / 4 for k in (0, 1)]
    com_a = [sum(after[i][k] for i in members) / 4 for k in (0, 1)]
    change = DT2 - DT1
    # one step of dt 0.02 after the map: the free disk drifts at its velocity, the cluster
    # (its drag already relaxed) at the streaming velocity of its centre
    want_com = com_b[0] - change * HR * (com_b[1] / L - 0.5) + RATE * 15.5 * DT2
    want_free = before[1][0] - change * HR * (before[1][1] / L - 0.5) + RATE * 3.0 * DT2
    moved = com_a[0] - com_b[0]
    c.check(shape < 1e-12 and abs(com_a[0] - want_com) < 1e-12 and abs(com_a[1] - com_b[1]) < 1e-14 and
            abs(after[1][0] - want_free) < 1e-12,
            f"binder-held cluster through the dt change ({np_} rank(s)): shape kept to {shape:.1e}, centre moved "
            f"by {moved:+.6f} (map at the centre plus one step: {want_com - com_b[0]:+.6f}), free disk by "
            f"{after[1][0] - before[1][0]:+.6f} (map plus one step: {want_free - before[1][0]:+.6f})")
c.finish()
