"""An atom outside the box when a run ends, across the sheared (Lees-Edwards) boundary.
Fix deform sets the box at the end of each step, so during a step the periodic images lag
the shear by h_rate x dt, and an atom that crosses the boundary is put back in at the next
rebuild in the box of the step before, with them. An atom can still be outside when a run
ends (it left after the last rebuild: pair hard/overlap's contact rule moves atoms after
it, and a step need not rebuild); LAMMPS then puts it back in the next run's setup (or in
write_restart) in the current box, a step ahead of the images: it lands h_rate x dt off
its neighbours across the boundary (in the dense granular deck, 4.6 diameters, often deep
inside one of them). Pair hard/overlap's internal fix WETAGG/FLIPGUARD puts it back
itself at the end of the run, with the lag. Checked: a disk crossing the boundary
downward while the lists are rebuilt every 25 steps only, in one run of 30 steps against
two runs of 15 (it is outside at the split), and against a run, write_restart,
read_restart and a run, and a restart file written during the run (also with fix recenter/shear, which moves atoms
after the rebuild, defined before the first run or after it): the same positions and image flags to round-off, on 1 and 2 ranks
and in 3D, across y under xy shear and across z under xz shear (before the fix, the split
runs' disk ended h_rate x dt = 0.1 off in x)."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import PREAMBLE, Checks, run_lmp  # noqa: E402

c = Checks()
L, RATE, DT = 20.0, 0.5, 0.01
HR = RATE * L    # h_rate of the tilt: the images move on by HR x DT = 0.1 per step
YB, VY = 0.05, -0.5    # the crossing disk: leaves the box through y = 0 on step 11
XB, XA, YA = 10.0, 4.0, 10.0    # and a disk far from it (something else to integrate)


def deck(dim, runs, tail="", shear="xy"):
    """The two disks; with shear xz (3D) the disk crosses the z boundary instead of y."""
    z = "-0.5 0.5" if dim == 2 else f"0 {L}"
    across = 1 if shear == "xy" else 2
    b = [XB, L / 2, 0.0 if dim == 2 else L / 2]
    b[across] = YB
    vb = [RATE * YB, 0.0, 0.0]
    vb[across] = VY
    a = [XA, YA, 0.0 if dim == 2 else L / 2]
    va = RATE * a[across]
    return PREAMBLE + f"""units lj
dimension {dim}
atom_style sphere
boundary p p p
comm_modify vel yes
region box prism 0 {L} 0 {L} {z} 0 0 0
create_box 1 box
create_atoms 1 single {b[0]} {b[1]} {b[2]}
create_atoms 1 single {a[0]} {a[1]} {a[2]}
set type 1 diameter 1.0
set type 1 mass 1.0
velocity all set 0.0 0.0 0.0
group b id 1
group a id 2
velocity b set {vb[0]} {vb[1]} {vb[2]}
velocity a set {va} 0.0 0.0
pair_style hard/overlap
pair_coeff * * 0.5
""" + styles(dim, shear) + f"timestep {DT}\n" + "\n".join(f"run {n}" for n in runs) + "\n" + tail


# the lists rebuilt on steps 25, 50, ... only: the disk that leaves on step 11 is outside
# the box when a run of 15 steps ends, and an uninterrupted run puts it back on step 25
def styles(dim, shear):
    return f"""neighbor 1.0 bin
neigh_modify delay 0 every 25 check no
fix move all nve
fix shear all deform 1 {shear} erate {RATE} remap v
{"fix 2d all enforce2d" if dim == 2 else ""}
"""
DUMP = "write_dump all custom end.txt id x y z ix iy iz modify sort id format float %.17g\n"


def state(path):
    with open(path) as fh:
        lines = fh.read().splitlines()
    start = lines.index(next(l for l in lines if l.startswith("ITEM: ATOMS"))) + 1
    return {int(w[0]): [float(v) for v in w[1:]] for w in (l.split() for l in lines[start:])}


def final(text, nprocs=1, workdir=None):
    rc, out, wd = run_lmp(text, nprocs=nprocs, workdir=workdir, timeout=300)
    if rc != 0:
        print(out[-2000:])
        return None, wd
    return state(os.path.join(wd, "end.txt")), wd


def miss(a, b):
    """Largest difference of positions (and whether every image flag agrees)."""
    if a is None or b is None:
        return float("inf"), False
    worst = max(abs(a[i][k] - b[i][k]) for i in a for k in range(3))
    return worst, all(a[i][3:] == b[i][3:] for i in a)


for dim, shear in ((2, "xy"), (3, "xy"), (3, "xz")):
    across = 1 if shear == "xy" else 2
    name = f"{dim}D, shear {shear}"
    whole, _ = final(deck(dim, [30], DUMP, shear))
    crossed = whole is not None and whole[1][3 + across] == -1 and whole[1][across] > L - 1
    c.check(crossed, f"{name}: the disk crossed the sheared boundary downward in the run of 30 steps "
            f"(at {whole[1][across] if whole else '?'}, image {whole[1][3 + across] if whole else '?'})")
    for np_ in ((1, 2) if dim == 2 else (1,)):
        split, _ = final(deck(dim, [15, 15], DUMP, shear), nprocs=np_)
        worst, images = miss(split, whole)
        c.check(worst < 1e-12 and images,
                f"{name}, {np_} rank(s): two runs of 15 steps end where one run of 30 does (positions "
                f"to {worst:.1e}, image flags {'equal' if images else 'differ'}; without the fix the disk "
                f"would be {HR * DT:g} off in x)")
    # the same across a restart: write_restart puts atoms in the box too
    first, wd = final(deck(dim, [15], "write_restart end.restart\n" + DUMP, shear))
    second = PREAMBLE + "read_restart end.restart\ncomm_modify vel yes\n" + styles(dim, shear) + \
        f"timestep {DT}\nrun 15\n" + DUMP
    after, _ = final(second, workdir=wd)
    worst, images = miss(after, whole)
    c.check(first is not None and worst < 1e-12 and images,
            f"{name}: run, write_restart, read_restart, run ends where the one run does (positions to "
            f"{worst:.1e}, image flags {'equal' if images else 'differ'})")
# a restart file written during the run ('restart 15': LAMMPS rebuilds on that step, so the
# disk is in the box), read in a fresh process and run on: the same end
whole, _ = final(deck(2, [30], DUMP))
first, wd = final(deck(2, [], "restart 15 mid.*.restart\nrun 30\n" + DUMP))
second = PREAMBLE + "read_restart mid.15.restart\ncomm_modify vel yes\n" + styles(2, "xy") + \
    f"timestep {DT}\nrun 15\n" + DUMP
after, _ = final(second, workdir=wd) if os.path.exists(os.path.join(wd, "mid.15.restart")) else (None, wd)
worst, images = miss(after, whole)
c.check(worst < 1e-12 and images,
        f"2D: a restart file written on step 15 of the run, read and run on: ends where the one run does "
        f"(positions to {worst:.1e}, image flags {'equal' if images else 'differ'})")
# fix recenter/shear moves every atom after the step's rebuild, so an atom near the
# boundary is outside the box whenever a step ends; on a step that writes a restart file
# LAMMPS wraps such an atom's coordinates in the file without its image flag or velocity
# (a velocity off by the full shear velocity once read). Disk 1 (y 0.073) is carried below
# y = 0 by the recentring (disk 2, held at the centre, rises at 0.5) on step 15, the step
# 'restart 15' writes: read back and run on, it ends where the one run does
def recentred(runs, tail=""):
    return PREAMBLE + f"""units lj
dimension 2
atom_style sphere
boundary p p p
comm_modify vel yes
region box prism 0 {L} 0 {L} -0.5 0.5 0 0 0
create_box 1 box
create_atoms 1 single 10.0 0.073 0.0
create_atoms 1 single 4.0 10.0 0.0
set type 1 diameter 1.0
set type 1 mass 1.0
group a id 2
velocity all set {RATE * 0.073} 0.0 0.0
velocity a set {RATE * 10.0} 0.5 0.0
pair_style hard/overlap
pair_coeff * * 0.5
""" + RECENTRED + f"timestep {DT}\n" + "\n".join(f"run {n}" for n in runs) + "\n" + tail


RECENTRED = """neighbor 1.0 bin
neigh_modify delay 0 every 1 check yes
fix move all nve
fix shear all deform 1 xy erate 0.5 remap v
fix 2d all enforce2d
fix hold a recenter/shear
"""
for np_ in (1, 2):
    whole, _ = final(recentred([30], DUMP), nprocs=np_)
    first, wd = final(recentred([], "restart 15 mid.*.restart\nrun 30\n" + DUMP), nprocs=np_)
    second = PREAMBLE + "read_restart mid.15.restart\ncomm_modify vel yes\n" + RECENTRED + \
        f"timestep {DT}\nrun 15\n" + DUMP
    after, _ = final(second, nprocs=np_, workdir=wd) if first else (None, wd)
    worst, images = miss(after, whole)
    same, _ = miss(first, whole)
    crossed = whole is not None and whole[1][4] == -1
    c.check(crossed and worst < 1e-12 and images and same < 1e-12,
            f"recentred, {np_} rank(s): the disk carried across the boundary on the step a restart file "
            f"is written; the run that writes it ends where one without does ({same:.1e}), and the run "
            f"from the file too (positions to {worst:.1e}, image flags {'equal' if images else 'differ'}; "
            f"LAMMPS alone: 1.4 off, image 0, velocity off by 10)")
# the same with fix recenter/shear defined after a first run: it then comes after the
# pair style's WETAGG/FLIPGUARD (made at that first run) in the order of end_of_step, and
# moves the atoms after the guard has put them in; it puts them in again itself
LATE = RECENTRED.replace("fix hold a recenter/shear\n", "")
for np_ in (1, 2):
    whole, _ = final(recentred([30], DUMP), nprocs=np_)
    late = recentred([], "restart 15 mid.*.restart\nrun 30\n" + DUMP).replace(
        RECENTRED, LATE + "run 0\nfix hold a recenter/shear\n")
    first, wd = final(late, nprocs=np_)
    second = PREAMBLE + "read_restart mid.15.restart\ncomm_modify vel yes\n" + RECENTRED + \
        f"timestep {DT}\nrun 15\n" + DUMP
    after, _ = final(second, nprocs=np_, workdir=wd) if first else (None, wd)
    worst, images = miss(after, whole)
    same, _ = miss(first, whole)
    c.check(worst < 1e-12 and images and same < 1e-12,
            f"recentred, fix recenter/shear defined after a first run, {np_} rank(s): the run that writes "
            f"the file ends where one without does ({same:.1e}), and the run from the file too (positions "
            f"to {worst:.1e}, image flags {'equal' if images else 'differ'})")
c.finish()
