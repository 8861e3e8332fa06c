"""Runs of the same deck on the same 3 ranks repeat bit for bit.

At a box flip fix deform migrates atoms with LAMMPS's Irregular, which appends the atoms a
rank receives in the order their messages arrive (MPI_ANY_SOURCE; with 3 or more ranks a rank
can receive from two), so the sums over atoms would round differently from run to run; the
pair style's flip guard (src/fix_flip_guard.h) then puts the owned atoms in an order of their
positions and IDs (doc/validation.md, "Reproducibility"); so it does after load balancing,
which migrates atoms the same way. Both decks run past two flips (the tilt starts at 0 and
flips at half the box, strain 0.5 and 1.5), and the Table 2 deck once more with recursive
bisection on 4 ranks, before the run and every 10 steps; each is run twice and its final
positions and velocities, written to 17 digits, must be identical."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import SOURCE, Checks, run_ok  # noqa: E402

c = Checks()
DUMP = "write_dump all custom final.dump id x y vx vy modify sort id format float %.17g\n"
CASES = [
    ("Table 2 agglomerate", os.path.join(SOURCE, "examples", "agglomerate", "in.agglomerate"),
     {"St": 0.018, "strain": 2, "snaps": 1000000, "out": "agg"}),
    ("Table 1 disks", os.path.join(SOURCE, "examples", "hopkins-louge", "in.hopkins-louge"),
     {"nu": 0.65, "e": 0.5, "Ld": 50, "strain": 2, "out": "hl"}),
]

# load balancing migrates atoms with Irregular too: before the run (balance) and during it
# (fix balance), here recursive bisection on 4 ranks, short of the first flip
BALANCED = [("comm_style tiled\nunits          lj", "units          lj"),
            ("balance        1.0 rcb\ngroup          gran type 1", "group          gran type 1"),
            ("fix            move   gran nve\nfix            bal all balance 10 1.0 rcb",
             "fix            move   gran nve")]
CASES.append(("Table 2 agglomerate, rcb balancing on 4 ranks", CASES[0][1],
              {"St": 0.018, "strain": 0.3, "snaps": 1000000, "out": "agg", "edits": BALANCED, "np": 4}))

for name, path, variables in CASES:
    variables = dict(variables)
    edits, nprocs = variables.pop("edits", []), variables.pop("np", 3)
    with open(path) as fh:
        deck = fh.read()
    for new, old in edits:
        if deck.count("\n" + old + "\n") != 1:
            raise AssertionError(f"the deck has no single line '{old}' to edit")
        deck = deck.replace("\n" + old + "\n", "\n" + new + "\n")
    deck += DUMP
    finals = []
    for attempt in range(2):
        out, workdir = run_ok(deck, variables=variables, nprocs=nprocs)
        with open(os.path.join(workdir, "final.dump")) as fh:
            finals.append(fh.read())
    atoms = len(finals[0].splitlines()) - 9
    c.check(atoms > 0 and finals[0] == finals[1],
            f"{name}: two runs on {nprocs} ranks end in the same state, bit for bit ({atoms} atoms)")

c.finish()
