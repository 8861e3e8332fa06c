"""Collisions conserve momentum to round-off on every step, in 2D and 3D, with newton on
and off, on 1, 2 and 3 ranks (a dense gas at rest: no Lees-Edwards jumps in velocity)."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import Checks, gas_deck, run_ok, thermo  # noqa: E402

c = Checks()
run = """compute p all reduce sum vx vy vz
compute coll all pair hard/overlap
thermo_style custom step c_p[1] c_p[2] c_p[3] c_coll[1] ke
thermo_modify format float %22.15e norm no
thermo 1
run 300
"""
for dim, nx, ny in ((2, 24, 24), (3, 8, 8)):
    for newton in ("on", "off"):
        for np_ in (1, 2, 3):
            deck = gas_deck(nx=nx, ny=ny, dim=dim, spacing=1.03, newton=newton, deform=False, e="0.7",
                            temp=1.0, dt=0.005, run=run)
            out, _ = run_ok(deck, nprocs=np_)
            rows = thermo(out)
            p0 = [rows[0][k] for k in ("c_p[1]", "c_p[2]", "c_p[3]")]
            drift = max(abs(r[k] - p0[i]) for r in rows for i, k in enumerate(("c_p[1]", "c_p[2]", "c_p[3]")))
            ncoll = sum(r["c_coll[1]"] for r in rows)
            natoms = nx * ny * (nx if dim == 3 else 1)
            ke_lost = rows[0]["KinEng"] > rows[-1]["KinEng"]
            c.check(ncoll > natoms and drift < 1e-11 * natoms and ke_lost,
                    f"{dim}D newton {newton} {np_} ranks: {ncoll:.0f} collisions in {len(rows)} steps, "
                    f"max momentum drift {drift:.2e}, energy {rows[0]['KinEng']:.4f} -> {rows[-1]['KinEng']:.4f}")
# elastic collisions: the simultaneous solver conserves kinetic energy (binary and multiple
# contacts alike, to the solver tolerance 1e-6 per step); a dense gas has many multiple
# contacts per step
for np_ in (1, 2):
    deck = gas_deck(nx=24, ny=24, spacing=1.03, deform=False, e="1.0", temp=1.0, dt=0.01, run=run)
    out, _ = run_ok(deck, nprocs=np_)
    rows = thermo(out)
    ke0 = rows[0]["KinEng"]
    worst = max(abs(r["KinEng"] - ke0) for r in rows) / ke0
    c.check(worst < 1e-5 and sum(r["c_coll[1]"] for r in rows) > 1000,
            f"e = 1, {np_} ranks: kinetic energy constant to {worst:.1e} relative over {len(rows)} steps")
c.finish()
