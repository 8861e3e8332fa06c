"""pair_style hard/overlap finds its pairs itself (issue 9): with 'neighbors contacts' (the
default) each step's pairs within contact from cells, with 'neighbors own' from its own
neighbor list (core/size_neighbors.h), and it falls back to LAMMPS's list where that would
hold other pairs. The own list holds the pairs of LAMMPS's, in another order, so the same
sheared deck with 'neighbors own' and 'neighbors lammps' must find the same collisions on
every step and follow the same trajectory to round-off, on 1 and 2 ranks, with and without
fix neighbor/shear; 'neighbors contacts' yields the pairs within contact in the order of
the own list, so its trajectory is the own list's bit for bit (also with reach). LAMMPS is
asked for no list where the style makes its own, fix binder/bridges shares it (and so gets
the list with its skin under 'contacts'), chains do too, and neigh_modify exclude and
pair_style hybrid get LAMMPS's list, whose exclusions hold."""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import SOURCE, Checks, gas_deck, read_dump, run_ok, thermo  # noqa: E402

c = Checks()
STEPS = 200

_, init_dir = run_ok(gas_deck(nx=30, ny=30, spacing=1.3, deform=True, temp=1.0, e="0.7",
                              run="write_data init.data"))
DATA = os.path.join(init_dir, "init.data")


def lists_requested(out):
    """The lists LAMMPS builds, per run (newer LAMMPS versions print no count for none)."""
    return [int(n) for n in re.findall(r"(\d+) neighbor lists, perpetual", out)] or [0]


def sheared_run(neighbors, nprocs, extra=""):
    run = f"""pair_style hard/overlap neighbors {neighbors}
{extra}
atom_modify sort 0 0.0
compute coll all pair hard/overlap
thermo_style custom step c_coll[1] c_coll[2]
thermo_modify norm no
thermo 1
dump d all custom 1 traj.dump id vx vy
dump_modify d sort id format float %20.15g
run {STEPS}
"""
    out, wd = run_ok(gas_deck(deform=True, e="0.7", dt=0.01, run=run, data=DATA), nprocs=nprocs)
    rows = [(int(r["Step"]), r["c_coll[1]"]) for r in thermo(out)]
    sheared_run.log = out
    return rows, read_dump(os.path.join(wd, "traj.dump")), lists_requested(out)


CONTACTS_LINE = "each step's pairs come from cells"
FALLBACK_LINE = "pairs from the style's own neighbor list, made at each neighbor build (neighbors contacts"


def max_velocity_diff(a, b):
    (_, va), (_, vb) = a, b
    return max(abs(x - y) for i in va for x, y in zip(va[i], vb[i]))


for nprocs in (1, 2):
    for extra, label in (("", "rebuilding every step"), ("fix nb all neighbor/shear", "fix neighbor/shear")):
        lmp_rows, lmp_dump, lmp_lists = sheared_run("lammps", nprocs, extra)
        own_rows, own_dump, own_lists = sheared_run("own", nprocs, extra)
        total = sum(n for _, n in own_rows)
        c.check(own_rows == lmp_rows and total > 1000,
                f"{nprocs} rank(s), {label}: the same collisions on each of {STEPS} steps ({total:.0f} in all)")
        d = max_velocity_diff(lmp_dump, own_dump)
        c.check(d < 1e-9, f"{nprocs} rank(s), {label}: velocities of every atom on the last step agree, "
                f"max difference {d:.2e}")
        c.check(own_lists == [0] and lmp_lists == [1],
                f"{nprocs} rank(s), {label}: LAMMPS builds no list for the style's own "
                f"(lists requested: {own_lists} own, {lmp_lists} lammps)")
        if nprocs == 1 and not extra:
            plain_dump = own_dump
        con_rows, con_dump, con_lists = sheared_run("contacts", nprocs, extra)
        d = max_velocity_diff(own_dump, con_dump)
        c.check(con_rows == own_rows and d == 0.0 and con_lists == [0] and CONTACTS_LINE in sheared_run.log,
                f"{nprocs} rank(s), {label}: neighbors contacts finds the own list's collisions on each step "
                f"and gives its velocities bit for bit (max difference {d:.1e}; lists requested {con_lists}; "
                f"the log says so)")

# reach: the pairs short of contact by up to reach come from the cells too; chains look again
# after the step's moves, so they keep the list with its skin
for extra, label in (("pair_style hard/overlap reach 0.3 neighbors {}", "reach 0.3"),
                     ("pair_style hard/overlap chains yes neighbors {}", "chains yes")):
    own = sheared_run("own", 1, extra.format("own"))
    con = sheared_run("contacts", 1, extra.format("contacts"))
    log = sheared_run.log
    said = (CONTACTS_LINE in log) if label.startswith("reach") else (FALLBACK_LINE in log)
    moved = max_velocity_diff(plain_dump, own[1])
    c.check(con[0] == own[0] and max_velocity_diff(own[1], con[1]) == 0.0 and said and moved > 1e-6,
            f"{label}: neighbors contacts gives the own list's trajectory bit for bit, and the log says "
            f"which pairs it used (the setting itself changed the velocities by up to {moved:.2g})")

# where LAMMPS's list would hold other pairs, the style takes it: exclusions (which must
# hold: no collisions), and the style under pair_style hybrid (same collisions as alone)
own_rows, _, _ = sheared_run("own", 1)
rows, _, lists = sheared_run("own", 1, "neigh_modify exclude type 1 1")
c.check(lists == [1] and sum(n for _, n in rows) == 0,
        f"neigh_modify exclude: LAMMPS's list ({lists} requested), no collisions of the excluded type pair "
        f"({sum(n for _, n in rows):.0f})")
out, wd = run_ok(gas_deck(deform=True, e="0.7", dt=0.01, data=DATA, run=f"""pair_style hybrid hard/overlap
pair_coeff * * hard/overlap 0.7
atom_modify sort 0 0.0
compute coll all pair hard/overlap
thermo_style custom step c_coll[1]
thermo_modify norm no
thermo 1
run {STEPS}
"""))
rows = [(int(r["Step"]), r["c_coll[1]"]) for r in thermo(out)]
c.check(lists_requested(out) == [1] and rows == own_rows,
        f"under pair_style hybrid: LAMMPS's list ({lists_requested(out)} requested), the same collisions "
        f"on each of {STEPS} steps as the style alone")

# fix binder/bridges shares the style's list: LAMMPS builds none (the Table 2 deck with bridges)
deck = os.path.join(SOURCE, "examples", "agglomerate", "in.agglomerate")
with open(deck) as fh:
    text = fh.read()
out, _ = run_ok(text, variables={"binder": "bridges", "strain": "0.5", "snaps": "100", "out": "b"})
c.check(all(n == 0 for n in lists_requested(out)) and FALLBACK_LINE in out,
        f"fix binder/bridges with the style's list: lists requested {lists_requested(out)}, and the log "
        f"says the bridges read the list with its skin")
c.finish()
