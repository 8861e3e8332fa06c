"""The example decks (Table 2's agglomerate, Table 1's sheared disks) give the same first
50 steps on 1, 2 and 4 ranks, with the decks' own processor grid (1 by 2 on two ranks:
px 1, the cut across y through the agglomerate at every tilt) and the cuts set otherwise
(processors 2 1 1 and 1 2 1), and with static and dynamic load balancing that moves the cuts
and migrates atoms during the run.

The decks are the shipped ones, cut before their first run, with two changes that make the
initial state independent of the decomposition (create_atoms numbers atoms per rank, so the
IDs, and with them the velocities LAMMPS draws per ID, depend on the rank count): the
random velocities are drawn per position ('loop geom'), and atoms are matched between runs
by their initial position (fix store/state), not by ID.

Not every case can agree to round-off: the agglomerate's lattice neighbours touch exactly,
and whether such a pair overlaps is decided by the last bit of its distance, which
differs between decompositions (doc/validation.md, "Decomposition"). The bridges case was
first tried at St_def 2, where 4 ranks meet such a tie on step 1 (3e-6 in velocities, then
growing); it runs here at St_def 0.18, where no tie occurs in 50 steps; the St_def 2
measurement is described in doc/validation.md."""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import SOURCE, Checks, run_ok  # noqa: E402

c = Checks()
STEPS = 50
TOL = 1e-10


def cut_deck(path, stop, grid, balance, probes):
    """The deck up to the line starting with 'stop', then 50 steps written to final.dump."""
    with open(path) as fh:
        text = fh.read()
    head = text[:text.index("\n" + stop) + 1]
    head = head.replace("dist gaussian mom yes", "dist gaussian mom yes loop geom")
    if grid:
        head = head.replace("\nregion         box", f"\nprocessors     {grid}\nregion         box", 1)
    tail = f"""fix init all store/state 0 x y
dump d all custom {STEPS} final.dump id f_init[1] f_init[2] x y vx vy
dump_modify d sort id format float %22.16g
{balance}
timestep 0.01
run {STEPS}
print "PROBES {' '.join('$(%s:%%.16g)' % p for p in probes)}"
"""
    if "fix bal" in balance:
        tail += 'print "BALANCED iterations $(f_bal[2]) imbalance $(f_bal[3]) after $(f_bal)"\n'

    return head + tail


def final_state(out_dir):
    """{initial position: (x, y, vx, vy)} at the last frame of final.dump."""
    with open(os.path.join(out_dir, "final.dump")) as fh:
        lines = fh.read().splitlines()
    start = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    state = {}
    for line in lines[start + 1:]:
        w = [float(x) for x in line.split()[1:]]
        state[(round(w[0], 6), round(w[1], 6))] = w[2:]
    return state


def probes_of(out):
    m = re.search(r"^PROBES (.*)$", out, re.M)
    return [float(x) for x in m.group(1).split()] if m else []


def compare(name, ref, got, ref_probes, got_probes):
    same_atoms = set(ref) == set(got)
    c.check(same_atoms, f"{name}: the same {len(ref)} atoms (matched by initial position)")
    if not same_atoms:
        return
    dx = max(abs(a - b) for k in ref for a, b in zip(ref[k][:2], got[k][:2]))
    dv = max(abs(a - b) for k in ref for a, b in zip(ref[k][2:], got[k][2:]))
    dp = max((abs(a - b) / max(1e-300, abs(a)) for a, b in zip(ref_probes, got_probes)), default=1.0)
    c.check(len(got_probes) == len(ref_probes) > 0 and max(dx, dv, dp) < TOL,
            f"{name}: after {STEPS} steps max |dx| {dx:.1e}, max |dv| {dv:.1e}, "
            f"outputs relative {dp:.1e} (tolerance {TOL:g})")


CASES = [
    # (name, ranks, processors grid, balance command)
    ("2 ranks", 2, "", ""),
    ("2 ranks, processors 2 1 1", 2, "2 1 1", ""),
    ("2 ranks, processors 1 2 1", 2, "1 2 1", ""),
    ("4 ranks (2 x 2)", 4, "2 2 1", ""),
    ("2 ranks, balance shift x", 2, "2 1 1", "balance 1.0 shift x 20 1.0"),
    ("2 ranks, cut moved to x = 0.3", 2, "2 1 1", "balance 1.0 x 0.3"),
    ("2 ranks, fix balance every 10 steps", 2, "2 1 1", "fix bal all balance 10 1.0 shift x 20 1.0"),
]

DECKS = [
    ("Table 2 agglomerate", os.path.join(SOURCE, "examples", "agglomerate", "in.agglomerate"),
     "write_dump     all custom", {"St": 0.018},
     ["c_shape[2]", "c_shape[3]", "v_rotations", "v_dissipated", "c_coll[1]", "f_stats[4]"]),
    ("Table 2 agglomerate with breaking bridges", os.path.join(SOURCE, "examples", "agglomerate", "in.agglomerate"),
     "write_dump     all custom", {"St": 0.18, "binder": "bridges", "rupture": 0.002},
     ["c_shape[2]", "v_rotations", "v_dissipated", "f_bridges[1]", "f_bridges[2]", "c_frag[1]"]),
    ("Table 1 disks", os.path.join(SOURCE, "examples", "hopkins-louge", "in.hopkins-louge"),
     "timestep       ${dt0}", {"Ld": 50},
     ["c_pc[1]", "c_pc[2]", "c_pc[4]", "c_pk[4]", "c_coll[1]", "f_stats[4]"]),
]

for deck_name, path, stop, variables, probes in DECKS:
    ref_out, ref_dir = run_ok(cut_deck(path, stop, "", "", probes), variables=variables)
    ref, ref_probes = final_state(ref_dir), probes_of(ref_out)
    moved = max(abs(a - b) for k, v in ref.items() for a, b in zip(k, v[:2]))
    c.check(moved > 1e-3, f"{deck_name}: the atoms moved ({moved:.3f}), so the comparison has teeth")
    for name, nprocs, grid, balance in CASES:
        out, wd = run_ok(cut_deck(path, stop, grid, balance, probes), variables=variables, nprocs=nprocs)
        if not grid:
            # the decks' own grid cuts across y only (px 1), through the recentred agglomerate
            grids = re.findall(r"(\d+ by \d+ by \d+) MPI processor grid", out)
            c.check(grids == ["1 by 2 by 1"], f"{deck_name}, {name}: the deck's default grid is 1 by 2 by 1 ({grids})")
        if balance.startswith("balance"):
            m = re.search(r"initial/final imbalance factor\s*=\s*(\S+)\s+(\S+)", out)
            # shift balances the agglomerate's uneven load (the uniform Table 1 lattice is
            # balanced already); 'x 0.3' moves the cut off the middle in either deck
            c.check(bool(m) and (float(m.group(2)) != float(m.group(1)) or "shift" in balance),
                    f"{deck_name}, {name}: balance set the cut (imbalance "
                    f"{m.group(1) if m else '?'} -> {m.group(2) if m else '?'})")
        elif balance:
            m = re.search(r"^BALANCED iterations (\S+) imbalance (\S+) after (\S+)", out, re.M)
            c.check(bool(m) and float(m.group(1)) > 0,
                    f"{deck_name}, {name}: fix balance rebalanced during the run "
                    f"({m.group(0) if m else 'no report'})")
        compare(f"{deck_name}, {name}", ref, final_state(wd), ref_probes, probes_of(out))
c.finish()
