"""fix recenter/shear in a pure granular shear flow (the Table 1 deck, nu = 0.5, e = 0.9,
L/d = 40): recentring on an arbitrary group (the disks that start in a disk of radius L/8
at the box centre, which then stream and spread with the flow) must leave the kinetic and
collisional stresses unchanged within statistical error, keep the group's centre of mass
at the box centre, and change the number of neighbor-list builds by less than 10 %.
The stresses are compared as means over three seeds (one chaotic run per seed and
variant): a single pair of runs differs by more than 3 standard errors in one of the six
components now and then without any effect of the fix (session 12: kin t12 at 3.2 on the
newest LAMMPS, while five seeds on LAMMPS 2021 gave |difference| <= 1.8 standard errors
in every component, of both signs)."""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import SOURCE, Checks, run_ok  # noqa: E402

sys.path.insert(0, os.path.join(SOURCE, "examples", "hopkins-louge"))
from analyze import NAMES, mean_stresses  # noqa: E402

STRAIN, DISCARD = 60, 10
c = Checks()
with open(os.path.join(SOURCE, "examples", "hopkins-louge", "in.hopkins-louge")) as fh:
    deck = fh.read()
anchor = "fix            2d all enforce2d\n"
assert anchor in deck
recentred = deck.replace(anchor, anchor + """region         middle sphere $(v_L/2) $(v_L/2) 0 $(v_L/8) units box
group          sub region middle
fix            centre sub recenter/shear
compute        cm sub com
variable       off equal sqrt((c_cm[1]-0.5*(xlo+xhi))^2+(c_cm[2]-0.5*(ylo+yhi))^2)/ly
fix            offset all print 25 "WETAGG offset $(v_off:%.3e) group $(count(sub))"
""")


SEEDS = (4928459, 11, 22)


def simulate(text, tag, seed):
    wd = os.path.join(os.getcwd(), f"{tag}{seed}")
    os.makedirs(wd, exist_ok=True)
    out, _ = run_ok(text, variables={"nu": 0.5, "e": 0.9, "Ld": 40, "strain": STRAIN, "out": tag, "seed": seed},
                    workdir=wd)
    stresses, _ = mean_stresses(os.path.join(wd, tag + ".stress.dat"), DISCARD)
    builds = sum(int(n) for n in re.findall(r"Neighbor list builds = (\d+)", out))
    steps = sum(int(n) for n in re.findall(r"Loop time of \S+ on \d+ procs for (\d+) steps", out))
    return out, stresses, builds, steps


def seed_mean(runs, k):
    """Mean over the seeds' runs of stress k and its standard error (from each run's)."""
    n = len(runs)
    return sum(r[k][0] for r in runs) / n, sum(r[k][1] ** 2 for r in runs) ** 0.5 / n


plain_runs, moved_runs = [], []
for seed in SEEDS:
    o0, st0, b0, s0 = simulate(deck, "plain", seed)
    o1, st1, b1, s1 = simulate(recentred, "recentred", seed)
    plain_runs.append(st0)
    moved_runs.append(st1)
    if seed == SEEDS[0]:
        out0, builds0, steps0, out1, builds1, steps1 = o0, b0, s0, o1, b1, s1

for k, name in enumerate(NAMES):
    (m0, e0), (m1, e1) = seed_mean(plain_runs, k), seed_mean(moved_runs, k)
    err = (e0 ** 2 + e1 ** 2) ** 0.5
    c.check(abs(m1 - m0) <= 3.0 * err,
            f"{name}, mean of {len(SEEDS)} seeds: recentred {m1:.3f} +- {e1:.3f} vs plain {m0:.3f} +- {e0:.3f} "
            f"(difference {m1 - m0:+.3f}, allowed 3 standard errors = {3 * err:.3f})")
rate0, rate1 = builds0 / steps0, builds1 / steps1
c.check(abs(rate1 / rate0 - 1.0) < 0.10,
        f"neighbor-list builds per step: recentred {rate1:.4f} ({builds1} in {steps1} steps) vs plain "
        f"{rate0:.4f} ({builds0} in {steps0}): ratio {rate1 / rate0:.3f} (must be within 10 %)")
offsets = [(float(a), int(b)) for a, b in re.findall(r"WETAGG offset (\S+) group (\d+)", out1)]
worst = max(o for o, _ in offsets)
c.check(len(offsets) > 50 and worst < 1e-6 and offsets[0][1] > 50,
        f"recentred group of {offsets[0][1]} disks: centre of mass at most {worst:.1e} box lengths from the "
        f"box centre over {len(offsets)} samples (every 25 steps; must be below 1e-6)")
c.finish()
