"""write_restart/read_restart keep the restitution coefficients: a restarted run continues
the trajectory of the uninterrupted one, without any pair_coeff after read_restart."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import PREAMBLE, Checks, gas_deck, read_dump, run_ok  # noqa: E402

c = Checks()
# type 2 atoms: every third one
first = """group odd id 1:576:3
set group odd type 2
set type 2 diameter 0.8
set type 2 mass 0.6
pair_coeff 1 1 0.9
pair_coeff 2 2 0.3
pair_coeff 1 2 0.6
run 200
write_restart gas.restart
dump d all custom 200 final.dump id x y vx vy
dump_modify d sort id format float %20.15g
run 200
"""
deck = gas_deck(nx=24, ny=24, spacing=1.1, deform=False, e="0.5", dt=0.01, run=first)
_, wd = run_ok(deck)
ref = read_dump(os.path.join(wd, "final.dump"))[1]

second = PREAMBLE + """
read_restart gas.restart
comm_modify vel yes
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
fix move all nve
fix 2d all enforce2d
timestep 0.01
dump d all custom 200 final.dump id x y vx vy
dump_modify d sort id format float %20.15g
run 200
"""
_, wd2 = run_ok(second, workdir=wd)
got = read_dump(os.path.join(wd2, "final.dump"))[1]
d = max(abs(x - y) for i in ref for x, y in zip(ref[i], got[i]))
c.check(d < 1e-8, f"restarted run matches the uninterrupted one after 200 steps: max difference {d:.2e}")

# with the coefficients changed the trajectory must differ: the comparison has teeth
_, wd3 = run_ok(second.replace("timestep 0.01", "timestep 0.01\npair_coeff 1 2 0.1"), workdir=wd)
got3 = read_dump(os.path.join(wd3, "final.dump"))[1]
d3 = max(abs(x - y) for i in ref for x, y in zip(ref[i], got3[i]))
c.check(d3 > 1e-3, f"changing one coefficient after the restart changes the trajectory ({d3:.2e})")
c.finish()
