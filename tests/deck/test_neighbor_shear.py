"""fix neighbor/shear rebuilds neighbor lists only when the displacements relative to the
box's deformation could let a pair be missed (issue 9). The same sheared hard-disk deck
with it and with LAMMPS's rebuild every step must find the same collisions on every step
and follow the same trajectory to round-off, on 1 and 2 ranks, with far fewer builds; and
unfix gives the user's own neighbor settings back."""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import Checks, gas_deck, read_dump, run_ok, thermo  # noqa: E402

c = Checks()
STEPS = 200
DT = 0.01
RATE = 1.0    # fix deform erate in gas_deck

# one initial state for all runs, so IDs and velocities do not depend on the ranks; dense
# enough (nu 0.46) that many pairs touch across the Lees-Edwards and processor boundaries
_, init_dir = run_ok(gas_deck(nx=30, ny=30, spacing=1.3, deform=True, temp=1.0, e="0.7",
                              run="write_data init.data"))
DATA = os.path.join(init_dir, "init.data")


def sheared_run(fix, nprocs):
    run = f"""{fix}
atom_modify sort 0 0.0
compute coll all pair hard/overlap
thermo_style custom step c_coll[1] c_coll[2]
thermo_modify norm no
thermo 1
dump d all custom 1 traj.dump id y vx vy iy
dump_modify d sort id format float %20.15g
run {STEPS}
"""
    deck = gas_deck(deform=True, e="0.7", dt=DT, run=run, data=DATA)
    out, wd = run_ok(deck, nprocs=nprocs)
    builds = int(re.findall(r"Neighbor list builds = (\d+)", out)[0])
    rows = [(int(r["Step"]), r["c_coll[1]"]) for r in thermo(out)]
    return rows, frames(os.path.join(wd, "traj.dump")), builds


def frames(path):
    """Per step {id: (y unwrapped, vx, vy)} with the velocity of the unwrapped atom: x is
    compared through the velocities, because LAMMPS wraps x across the Lees-Edwards
    boundary with the box of the step before (the box moves at the end of the step), so
    an unwrapped x is off by one step's tilt once an atom has wrapped, and the two runs
    wrap at different steps."""
    with open(path) as fh:
        lines = fh.read().splitlines()
    out, i = [], 0
    while i < len(lines):
        if lines[i].startswith("ITEM: BOX"):
            ly = float(lines[i + 2].split()[1]) - float(lines[i + 2].split()[0])
        if lines[i].startswith("ITEM: ATOMS"):
            frame, i = {}, i + 1
            while i < len(lines) and not lines[i].startswith("ITEM"):
                w = lines[i].split()
                y, vx, vy, iy = float(w[1]), float(w[2]), float(w[3]), int(w[4])
                frame[int(w[0])] = (y + iy * ly, vx + iy * RATE * ly, vy)
                i += 1
            out.append(frame)
            continue
        i += 1
    return out


def max_diff(a, b):
    return max(abs(x - y) for fa, fb in zip(a, b) for i in fa for x, y in zip(fa[i], fb[i]))


for nprocs in (1, 2):
    every_rows, every_final, every_builds = sheared_run("", nprocs)
    fix_rows, fix_final, fix_builds = sheared_run("fix nb all neighbor/shear", nprocs)
    total = sum(n for _, n in every_rows)
    same = every_rows == fix_rows
    if not same:
        bad = [(a, b) for a, b in zip(every_rows, fix_rows) if a != b][:5]
        print("first differing steps (step, collisions):", bad)
    c.check(same and total > 1000, f"{nprocs} rank(s): the same collisions on each of {STEPS} steps "
            f"({total:.0f} in all)")
    d = max_diff(every_final, fix_final)
    c.check(d < 1e-9, f"{nprocs} rank(s): trajectories (y, vx, vy of every atom on every step) agree "
            f"over {STEPS} steps, max difference {d:.2e}")
    c.check(every_builds >= STEPS and fix_builds < every_builds / 3,
            f"{nprocs} rank(s): neighbor builds {fix_builds} against {every_builds} when rebuilding every step")

# unfix restores LAMMPS's own decisions (neigh_modify once stays as the user left it)
run = """fix nb all neighbor/shear
run 50
unfix nb
run 50
"""
out, _ = run_ok(gas_deck(deform=True, e="0.7", dt=0.02, run=run, data=DATA))
builds = [int(b) for b in re.findall(r"Neighbor list builds = (\d+)", out)]
c.check(len(builds) == 2 and builds[0] < 25 and builds[1] >= 50,
        f"after unfix LAMMPS rebuilds every step again: builds {builds} in two runs of 50 steps")

# bad input: tests/deck/test_bad_inputs.py
c.finish()
