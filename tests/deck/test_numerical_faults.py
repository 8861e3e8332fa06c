"""Numerical faults are reported by atom and step, never passed on as silent garbage:
a non-finite position or velocity and lost atoms stop the run with an ERROR naming the
atoms; a pair overlapping beyond 'maxoverlap' and a contact solve that runs out of sweeps
(in a phase, or with a phase's pushes left unanswered) give WARNINGs naming the atoms and the
step (at most 10 of a kind since the pair style was defined, over all runs); a tolerance
below the rounding of the velocities does not count steps as unconverged. 1 and 2 ranks."""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import PREAMBLE, Checks, deck_start, gas_deck, run_lmp, turning_cluster  # noqa: E402

c = Checks()


def run(deck, nprocs=1):
    rc, out, _ = run_lmp(deck, nprocs=nprocs, timeout=300)
    crashed = any(s in out for s in ("Segmentation", "signal", "core dumped", "terminate called"))
    return rc, out, crashed


def box_deck(atoms, style="", run_="run 10", boundary="p p p", extra=""):
    """A 10 x 10 box with the given 'create_atoms single' lines and velocities."""
    return f"""{PREAMBLE}
units lj
dimension 2
atom_style sphere
boundary {boundary}
comm_modify vel yes
region box block 0 10 0 10 -0.5 0.5
create_box 1 box
{atoms}
set type 1 diameter 1.0
set type 1 mass 1.0
pair_style hard/overlap {style}
pair_coeff * * 0.5
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
fix move all nve
fix 2d all enforce2d
timestep 0.01
{extra}
{run_}
"""


# 1. a non-finite velocity (infinite, from a variable) stops the run at once, naming the atom
for np_ in (1, 2):
    deck = gas_deck(nx=12, ny=12, run="variable huge atom 1e308*10\nset atom 7 vx v_huge\nrun 10")
    rc, out, crashed = run(deck, np_)
    ok = rc != 0 and not crashed and re.search(r"ERROR.*atom 7 has position .* and velocity \(inf", out) \
        and "on step 0" in out
    if not ok:
        print(out[-2000:])
    c.check(bool(ok), f"infinite velocity of atom 7 ({np_} rank(s)): ERROR naming atom 7 and step 0 (exit {rc})")

# 2. a pair overlapping by 70 % of its contact distance: a warning naming both atoms
two = "create_atoms 1 single 4.0 5.0 0.0\ncreate_atoms 1 single 4.3 5.0 0.0\n" \
      "group a id 1\ngroup b id 2\nvelocity a set 0.1 0.0 0.0\nvelocity b set -0.1 0.0 0.0"
rc, out, crashed = run(box_deck(two))
warns = re.findall(r"WARNING: Pair style hard/overlap: atoms (\d+) and (\d+) overlap by ([0-9.]+) of their "
                   r"contact distance at \([0-9.e+-]+, [0-9.e+-]+, [0-9.e+-]+\) on step (\d+) \(maxoverlap 0.5\)", out)
c.check(rc == 0 and not crashed and warns and set(warns[0][:2]) == {"1", "2"} and
        abs(float(warns[0][2]) - 0.7) < 1e-3 and warns[0][3] == "0",
        f"70 % overlap: warning for atoms 1 and 2 on step 0 ({warns[:1]})")
rc, out, _ = run(box_deck(two, style="maxoverlap 0.8"))
c.check(rc == 0 and "of their contact distance" not in out, "maxoverlap 0.8: no warning for the 70 % overlap")
rc, out, _ = run(box_deck(two, style="maxoverlap none"))
c.check(rc == 0 and "of their contact distance" not in out, "maxoverlap none: no warning")

# 2b. the same pair, separating slowly, stays beyond maxoverlap for the whole run: after 10
# warnings compute pair keeps counting the steps (element 6, the setup solve included) and
# gives the last step's deepest overlap (element 7); a restart carries the count on
counted = """compute coll all pair hard/overlap
thermo_style custom step c_coll[6] c_coll[7]
thermo_modify norm no
thermo 1"""
for np_ in (1, 2):
    rc, out, wd = run_lmp(box_deck(two, extra=counted, run_="run 15\nwrite_restart deep.restart"), nprocs=np_,
                          timeout=300)
    rows = [r.split() for r in out.splitlines() if re.match(r"\s+15\s+\S+\s+\S+\s*$", r)]
    nwarn = len(re.findall(r"WARNING: Pair style hard/overlap: atoms", out))
    deep, deepest = (float(rows[-1][1]), float(rows[-1][2])) if rows else (-1, -1)
    # two disks 0.3 apart closing at 0.2 leave at 0.1 (e = 0.5): overlap 0.7 - 0.1 x t
    c.check(rc == 0 and nwarn == 10 and "only counted (compute pair hard/overlap, element 6)" in out and
            deep == 16 and abs(deepest - (0.7 - 0.1 * 0.15)) < 2e-3,
            f"a lasting deep overlap ({np_} rank(s)): {nwarn} warnings, {deep:.0f} steps counted "
            f"(expected 16), deepest of the last step {deepest:.4f} (expected {0.7 - 0.015:.4f})")
    more = f"""{PREAMBLE}
read_restart deep.restart
comm_modify vel yes
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
fix move all nve
fix 2d all enforce2d
{counted}
run 5
"""
    rc, out, _ = run_lmp(more, nprocs=np_, workdir=wd, timeout=300)
    rows = [r.split() for r in out.splitlines() if re.match(r"\s+20\s+\S+\s+\S+\s*$", r)]
    deep = float(rows[-1][1]) if rows else -1
    c.check(rc == 0 and deep == 21, f"after read_restart and 5 more steps ({np_} rank(s)): {deep:.0f} steps "
            "counted (expected 21: the count is restored, the restart's setup does not solve again)")

# 3. a dense cluster with a budget of 2 sweeps: warnings name the step, the sweeps and a pair,
# at most 10 of them, and the count of unconverged steps keeps going in compute pair
def two_sweeps(runs):
    """A touching 16 x 16 lattice solved with 2 sweeps a step, 40 steps in the given runs."""
    return gas_deck(nx=16, ny=16, spacing=1.0, e="0.9", run="""pair_style hard/overlap sweeps 2
pair_coeff * * 0.9
compute coll all pair hard/overlap
thermo_style custom step c_coll[5]
thermo_modify norm no
""" + "\n".join(f"run {n}" for n in runs))


for np_ in (1, 2):
    rc, out, crashed = run(two_sweeps([40]), np_)
    w = re.findall(r"WARNING: Pair style hard/overlap: contact solve not converged on step (\d+) after 2 "
                   r"sweeps: atoms (\d+) and (\d+) miss their target by ([0-9.eE+-]+)", out)
    steps = [row for row in out.splitlines() if re.match(r"\s+40\s", row)]
    unconverged = float(steps[-1].split()[1]) if steps else -1
    c.check(rc == 0 and not crashed and 1 <= len(w) <= 10 and "further such warnings" in out and
            unconverged > 10,
            f"sweeps 2 on a touching lattice ({np_} rank(s)): {len(w)} warnings naming pairs "
            f"(first: step {w[0][0] if w else '?'}, atoms {w[0][1] if w else '?'} and "
            f"{w[0][2] if w else '?'}), {unconverged:.0f} unconverged steps counted")

# 3a. the same in runs of 10 steps, as the decks run long simulations (a strain unit per
# run): the 10 warnings hold since the pair style was defined, not per run, so the four
# runs print 10 in all (before, up to 10 each), while compute pair counts every step
for np_ in (1, 2):
    rc, out, crashed = run(two_sweeps([10, 10, 10, 10]), np_)
    w = re.findall(r"WARNING: Pair style hard/overlap: contact solve not converged on step (\d+)", out)
    steps = [row for row in out.splitlines() if re.match(r"\s+40\s", row)]
    unconverged = float(steps[-1].split()[1]) if steps else -1
    c.check(rc == 0 and not crashed and unconverged > 10 and len(w) == 10 and
            "further such warnings, in this run and later ones, are only counted" in out,
            f"sweeps 2 in four runs of 10 steps ({np_} rank(s)): {len(w)} warnings in all (expected 10), "
            f"{unconverged:.0f} unconverged steps counted")

# 3b. a tolerance below the rounding of the velocities: a slowly turning cluster held by a
# binder (nearly rigid, so the step's fastest approach is tiny) at tolerance 1e-10. The
# solver meets its targets to the rounding of the relative velocities, and a miss within
# that floor counts as met (doc/pair_hard_overlap.rst): no step is unconverged, whatever
# the budget. (Without the floor 9 to 103 of the 128 steps counted as unconverged, at random
# where a split run's round-off differs.)
cluster = f"""{deck_start()}
{turning_cluster(sweeps=100000)}
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
fix shear all deform 1 xy erate 0.5 remap v flip yes
fix drag all binder/stokes tau 0.02
fix 2d all enforce2d
compute coll all pair hard/overlap
thermo_style custom step c_coll[4] c_coll[5]
thermo_modify norm no
thermo 1
run 128
"""
for np_ in (1, 2):
    rc, out, crashed = run(cluster, np_)
    rows = [r.split() for r in out.splitlines() if re.match(r"\s+\d+\s+\S+\s+\S+\s*$", r)]
    rows = [r for r in rows if r[0].isdigit()]
    sweeps = [float(r[1]) for r in rows[1:]]
    unconverged = float(rows[-1][2]) if rows else -1
    c.check(rc == 0 and not crashed and len(rows) == 129 and unconverged == 0 and "not converged" not in out and
            max(sweeps) < 1000,
            f"tolerance 1e-10 on a turning binder cluster ({np_} rank(s)): {unconverged:.0f} unconverged steps of "
            f"{len(rows) - 1}, at most {max(sweeps) if sweeps else -1:.0f} sweeps in a step (budget 100000)")

# 3c. a cascade cut short by the budget: disk 1 strikes disk 2 (closing at 1, e = 0.5), which
# rests pressed on disk 3. Each phase here is an isolated pair, met exactly by one sweep:
# 1-2 leaves disk 1 at 0.25 and disk 2 at 0.75, pushed into disk 3; 2-3 leaves disk 2 at
# 0.1875, and disk 1 catches it up at 0.0625; and so on. With 'sweeps 1' the budget is gone
# after the first phase, with 'sweeps 2' after the second: the step counts as unconverged
# and the warning names the pair left approaching, at exactly those speeds (the step's
# fastest approach is 1). With the default budget the cascade runs to its end.
line = "create_atoms 1 single 4.02 5.0 0.0\ncreate_atoms 1 single 5.0 5.0 0.0\n" \
       "create_atoms 1 single 5.99 5.0 0.0\ngroup a id 1\nvelocity a set 1.0 0.0 0.0"
counted5 = "compute coll all pair hard/overlap\nthermo_style custom step c_coll[5]\nthermo_modify norm no\nthermo 1"
for np_ in (1, 2):
    for budget, left in ((1, ({"2", "3"}, 0.75)), (2, ({"1", "2"}, 0.0625)), (100, None)):
        rc, out, crashed = run(box_deck(line, style=f"sweeps {budget}", extra=counted5, run_="run 0"), np_)
        cut = re.findall(r"WARNING: Pair style hard/overlap: contact solve cut short on step (\d+): its (\d+) "
                         r"sweeps ran out with atoms (\d+) and (\d+) still approaching at ([0-9.eE+-]+) of the "
                         r"step's fastest approach", out)
        rows = [r.split() for r in out.splitlines() if re.match(r"\s+0\s+\S+\s*$", r)]
        unconverged = float(rows[-1][1]) if rows else -1
        if left:
            ok = rc == 0 and not crashed and len(cut) == 1 and cut[0][:2] == ("0", str(budget)) and \
                set(cut[0][2:4]) == left[0] and abs(float(cut[0][4]) - left[1]) < 1e-6 and unconverged == 1
        else:
            ok = rc == 0 and not crashed and not cut and "not converged" not in out and unconverged == 0
        c.check(ok, f"a struck disk pressed on a third, sweeps {budget} ({np_} rank(s)): "
                f"{cut if cut else 'no cut-short warning'}, {unconverged:.0f} unconverged steps (expected "
                f"{f'atoms {sorted(left[0])} at {left[1]}, 1' if left else 'none, 0'})")

# 4. an atom that leaves through a fixed boundary: the error names it and the step
fast = "create_atoms 1 single 2.0 2.0 0.0\ncreate_atoms 1 single 5.0 5.0 0.0\n" \
       "create_atoms 1 single 9.7 7.0 0.0\ngroup fast id 3\nvelocity fast set 10.0 0.0 0.0"
for np_ in (1, 2):
    rc, out, crashed = run(box_deck(fast, boundary="f p p"), np_)
    ok = rc != 0 and not crashed and re.search(r"ERROR.*1 of 3 atoms lost on step (\d+) \(first IDs missing: 3\)", out)
    if not ok:
        print(out[-2000:])
    c.check(bool(ok), f"atom 3 leaves through a fixed wall ({np_} rank(s)): ERROR naming atom 3 and the step")
rc, out, crashed = run(box_deck(fast, boundary="f p p", extra="thermo_modify lost warn"))
c.check(rc == 0 and re.search(r"WARNING.*1 of 3 atoms lost on step \d+ \(first IDs missing: 3\)", out) and
        out.count("atoms lost on step") == 1,
        "thermo_modify lost warn: one warning naming atom 3, the run goes on")
rc, out, crashed = run(box_deck(fast, boundary="f p p", extra="thermo_modify lost ignore"))
c.check(rc == 0 and "atoms lost" not in out, "thermo_modify lost ignore: nothing said, as LAMMPS itself")

# 5. bad values of the keyword
for bad in ("1.5", "0", "-0.1", "deep"):
    rc, out, crashed = run(box_deck(two, style=f"maxoverlap {bad}"))
    c.check(rc != 0 and not crashed and "ERROR" in out and bad in out,
            f"maxoverlap {bad}: ERROR naming the value (exit {rc})")
c.finish()
