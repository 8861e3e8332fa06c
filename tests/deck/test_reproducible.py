"""Runs of the same deck on the same 3 ranks repeat bit for bit.

At a box flip fix deform migrates atoms with LAMMPS's Irregular, which appends the atoms a
rank receives in the order their messages arrive (MPI_ANY_SOURCE; with 3 or more ranks a rank
can receive from two), so the sums over atoms would round differently from run to run; the
pair style's flip guard (src/fix_flip_guard.h) then puts the owned atoms in an order of their
positions and IDs (doc/validation.md, "Reproducibility"). Both decks run past two flips (the
tilt starts at 0 and flips at half the box, strain 0.5 and 1.5); each is run twice and its
final positions and velocities, written to 17 digits, must be identical."""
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

for name, path, variables in CASES:
    with open(path) as fh:
        deck = fh.read() + DUMP
    finals = []
    for attempt in range(2):
        out, workdir = run_ok(deck, variables=variables, nprocs=3)
        with open(os.path.join(workdir, "final.dump")) as fh:
            finals.append(fh.read())
    atoms = len(finals[0].splitlines()) - 9
    c.check(atoms > 0 and finals[0] == finals[1],
            f"{name}: two runs on 3 ranks end in the same state, bit for bit ({atoms} atoms)")

c.finish()
