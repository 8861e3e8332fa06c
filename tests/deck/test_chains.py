"""pair_style hard/overlap chains yes: a collision that a step's bounce brings about later
in the same step collides in that step. Three equal disks on a line, e = 1: A moving at 1
strikes B, which then strikes C, both within one step. The exact (event-driven) outcome
after the step is known in closed form; with chains no, C is still at rest and B overlaps
it. 1 and 2 ranks (the chain B -> C crosses the processor boundary), newton on and off, and
the same line of spheres in 3D.

pair_style hard/overlap reach: a push also goes on, in the same step, to a partner short of
contact (here by 0.2 of the contact distance, reach 0.3) once it makes the pair approach
fast enough to close the gap within the step. rule overlap (no position corrections), A
overlapping B after the drift: with reach the step ends with A and B at rest and C moving
at 1 (e = 1, equal masses), with reach 0 B is moving and C at rest; 1 and 2 ranks (the gap
B-C across the boundary), newton on and off, 2D and 3D."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import Checks, deck_start, read_dump, run_ok  # noqa: E402

c = Checks()
DT = 1.0
GAP_AB, GAP_BC = 0.2, 0.3    # surface gaps; contact distance 1 (unit diameters)
XA, XB = 0.0, 1.0 + GAP_AB
XC = XB + 1.0 + GAP_BC
# event-driven: A meets B at t1, B (now at speed 1, A at rest) meets C at t2, C moves on
T1 = GAP_AB
T2 = T1 + GAP_BC
EXACT = {1: (XA + T1, 0.0), 2: (XB + (T2 - T1), 0.0), 3: (XC + (DT - T2), 1.0)}


def line_run(xs, pair_style, nprocs, newton, dim, tally=""):
    """Three unit disks (spheres in 3D) at x = xs on a line, A moving at 1 towards the others,
    one step of dt 1 under 'pair_style'; the final positions and velocities by atom ID."""
    zlo, zhi = (-0.5, 0.5) if dim == 2 else (-5, 5)
    atoms = "\n".join(f"create_atoms 1 single {x} 0 0 units box" for x in xs)
    deck = f"""{deck_start(dim, newton)}
processors {'2 1 1' if nprocs == 2 else '1 1 1'}
region box block -6 10 -5 5 {zlo} {zhi} units box
create_box 1 box
{atoms}
set type 1 diameter 1.0
set type 1 mass 1.0
velocity all set 0 0 0 units box
group a id 1
velocity a set 1 0 0 units box
{pair_style}
pair_coeff * * 1.0
neighbor 1.0 bin
neigh_modify delay 0 every 1 check yes
fix move all nve
{'fix 2d all enforce2d' if dim == 2 else ''}
timestep {DT}
{tally}
run 1
write_dump all custom final.dump id x vx vy modify sort id format float %20.15g
"""
    _, wd = run_ok(deck, nprocs=nprocs)
    return read_dump(os.path.join(wd, "final.dump"))[1]


def chain_run(chains, nprocs, newton, dim=2):
    return line_run((XA, XB, XC), f"pair_style hard/overlap chains {chains} maxoverlap none", nprocs, newton,
                    dim, "compute coll all pair hard/overlap\nthermo_style custom step c_coll[1] c_coll[2]\nthermo 1")


for nprocs, newton, dim in [(1, "on", 2), (1, "off", 2), (2, "on", 2), (2, "off", 2), (1, "on", 3), (2, "off", 3)]:
    tag = f"{dim}D, {nprocs} rank(s), newton {newton}"
    got = chain_run("yes", nprocs, newton, dim)
    worst = max(max(abs(got[i][0] - x), abs(got[i][1] - v), abs(got[i][2]))
                for i, (x, v) in EXACT.items())
    c.check(worst < 1e-12, f"chains yes, {tag}: positions and velocities after the step "
                           f"equal the event-driven outcome (largest difference {worst:.2e})")
    plain = chain_run("no", nprocs, newton, dim)
    c.check(abs(plain[3][1]) < 1e-15 and abs(plain[2][1] - 1.0) < 1e-12,
            f"chains no, {tag}: C still at rest ({plain[3][1]:g}) and B moving at "
            f"{plain[2][1]:g} into it: the chain is left to the next step")


def reach_run(reach, nprocs, newton, dim=2):
    # after the drift A (at 1.0) overlaps B (1.5); B is short of C (2.7) by 0.2
    return line_run((0.0, 1.5, 2.7), f"pair_style hard/overlap rule overlap reach {reach} maxoverlap none",
                    nprocs, newton, dim)


for nprocs, newton, dim in [(1, "on", 2), (2, "on", 2), (2, "off", 2), (2, "off", 3)]:
    tag = f"{dim}D, {nprocs} rank(s), newton {newton}"
    got = reach_run(0.3, nprocs, newton, dim)
    want = {1: 0.0, 2: 0.0, 3: 1.0}
    worst = max(abs(got[i][1] - v) + abs(got[i][2]) for i, v in want.items())
    c.check(worst < 1e-12, f"reach 0.3, {tag}: A and B at rest, C moving at 1 after the step "
                           f"(velocities {[got[i][1] for i in (1, 2, 3)]}, largest difference {worst:.2e})")
    plain = reach_run(0.0, nprocs, newton, dim)
    c.check(abs(plain[3][1]) < 1e-15 and abs(plain[2][1] - 1.0) < 1e-12,
            f"reach 0, {tag}: C still at rest ({plain[3][1]:g}), B moving at {plain[2][1]:g}")
c.finish()
