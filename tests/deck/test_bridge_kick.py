"""The time-step dependence of a bridged agglomerate's response to one kick
(examples/agglomerate/in.kick: a 317-disk square lattice, one surface disk kicked, no
granular phase, no shear), at dt/tau = 36, 18, 9 and 4.5 against the smallest.

The measure is the deformation field after the motion has relaxed: the displacements from
the lattice less their mean and their best-fitting rigid rotation, compared between two
time steps as ||u_dt - u_ref|| / ||u_ref||.

1. Lattice neighbours 0.005 d apart, bridged across the gap, kick 0.0002 d/tau: no pair
   comes into contact, so only the bridges act, and their backward-Euler step with the
   end-of-step velocity gives a linear network the exact displacement for any dt/tau
   (DESIGN.md; doc/fix_binder_bridges.rst). Asserted: within 2 % at every dt/tau (session
   13: 0.6 % at 36, 0.1 % at 18 and 9; what remains is the geometry's change over a step).
2. Touching lattice (the Table 2 agglomerate's), the same kick: the kicked disk presses on
   its neighbours and the e = 0 collisions between bridged disks act at the ends of steps.
   The response then depends on dt at first order (session 13: 25 %, 15 % and 7 % at 36,
   18 and 9; the same at a 10 times larger kick, so it is not the geometry's change).
   Asserted: the difference shrinks with every halving of dt (the scheme converges);
   reported: its size.
3. Touching lattice with speculative contacts (fix binder/bridges speculative yes: the
   e = 0 collisions between bridged disks are resolved in the bridge solve, on the
   velocities of the coming drift, which can close a gap but not overlap a pair). Asserted:
   within 4 % at every dt/tau and below a fifth of the difference without them (session 14:
   1.8 %, 1.1 %, 0.5 %).
4. examples/agglomerate/in.flow: the same lattice deformed by a smooth drag towards simple
   shear (fix addforce), no collisions; E after 5 strain units at dt/tau 36, 18, 9 against
   4.5. Without 'forces yes' the drag's velocity change is added after the bridge solve and
   drifts undamped: E - 1 at dt/tau 36 is 39 % above its value at 4.5 (reported). With
   'forces yes' and 'centripetal yes', asserted within 3 % at every dt/tau (session 14:
   1.0 %, 0.5 %, 0.2 % for E). Asserted on the gyration aspect ratio (compute agglomerate
   (11)), E reported: E is the farthest pair of the round lattice, and several pairs are
   nearly as far, so round-off can hand the title to another pair. Session 17 met it: at
   dt/tau 4.5 two solver builds gave E = 1.01920 and 1.01655 (orientations 22.9 and 6.8
   degrees) for trajectories whose aspect ratios agree to 12 digits, and the same happened
   with the older build at tolerance 0.9e-8 instead of 1e-8.
5. The same flow with the lattice also pushed towards its centre (in.flow -var press 0.8), so
   that the shear meets contacts under load, as the granular pressure loads them in the Table
   2 deck; with forces, centripetal and speculative yes, asserted within 3 % at every dt/tau
   (session 16: 0.35 % at 36 for E; asserted on the aspect ratio, as in 4).
doc/validation.md ("Where the time-step dependence comes from") uses these numbers.

  python3 tests/deck/test_bridge_kick.py
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import SOURCE, Checks, read_dump, run_ok  # noqa: E402

DECK = open(os.path.join(SOURCE, "examples", "agglomerate", "in.kick")).read()
FLOW = open(os.path.join(SOURCE, "examples", "agglomerate", "in.flow")).read()
STEPS = (36, 18, 9, 4.5)
c = Checks()


def positions(extra, dt):
    variables = {"dt": dt, "out": "final"}
    variables.update(extra)
    out, wd = run_ok(DECK, variables=variables)
    c.check("KICK atoms 317 kicked 1 bridges 592" in out, f"{extra} dt {dt}: 317 disks, 1 kicked, 592 bridges")
    _, rows = read_dump(os.path.join(wd, "final.txt"))
    return {i: (xy[0], xy[1]) for i, xy in rows.items()}


def deformation(rows, spacing):
    """Displacements from the lattice, less their mean and the best-fitting rotation."""
    ids = sorted(rows)
    x0 = {i: (round(rows[i][0] / spacing) * spacing, round(rows[i][1] / spacing) * spacing) for i in ids}
    u = {i: (rows[i][0] - x0[i][0], rows[i][1] - x0[i][1]) for i in ids}
    n = len(ids)
    mx, my = sum(u[i][0] for i in ids) / n, sum(u[i][1] for i in ids) / n
    cx, cy = sum(x0[i][0] for i in ids) / n, sum(x0[i][1] for i in ids) / n
    u = {i: (u[i][0] - mx, u[i][1] - my) for i in ids}
    r = {i: (x0[i][0] - cx, x0[i][1] - cy) for i in ids}
    theta = sum(r[i][0] * u[i][1] - r[i][1] * u[i][0] for i in ids) / sum(r[i][0] ** 2 + r[i][1] ** 2 for i in ids)
    return {i: (u[i][0] + theta * r[i][1], u[i][1] - theta * r[i][0]) for i in ids}


def differences(extra, spacing=1.0):
    fields = {dt: deformation(positions(extra, dt), spacing) for dt in STEPS}
    ref = fields[STEPS[-1]]
    norm = math.sqrt(sum(a * a + b * b for a, b in ref.values()))
    out = {}
    for dt in STEPS[:-1]:
        diff = math.sqrt(sum((fields[dt][i][0] - ref[i][0]) ** 2 + (fields[dt][i][1] - ref[i][1]) ** 2 for i in ref))
        out[dt] = diff / norm
    return out, norm


gapped, size = differences({"gap": 0.005}, spacing=1.005)
print(f"REPORT: gapped lattice (bridges only), deformation rms {size / math.sqrt(317):.3e} d: "
      + ", ".join(f"dt/tau {dt}: {d:.4f}" for dt, d in gapped.items()))
c.check(all(d < 0.02 for d in gapped.values()),
        "bridges alone: the deformation after a kick is the same within 2 % for every dt/tau (36 to 4.5)")

touching, size = differences({})
print(f"REPORT: touching lattice, deformation rms {size / math.sqrt(317):.3e} d: "
      + ", ".join(f"dt/tau {dt}: {d:.4f}" for dt, d in touching.items()))
c.check(touching[36] > touching[18] > touching[9],
        f"touching lattice: the time-step difference shrinks with each halving of dt "
        f"({touching[36]:.3f}, {touching[18]:.3f}, {touching[9]:.3f})")
# (session 13 also reported tangential no, contacts yes and separate 1 here; their numbers
# are in doc/validation.md, and the runs were dropped to keep the test within its time
# under the sanitizers: `-var tangential no`, `-var contacts yes` or `-var separate 1` of
# examples/agglomerate/in.kick reproduce them)

speculative, size = differences({"speculative": "yes"})
print(f"REPORT: touching lattice, speculative yes, deformation rms {size / math.sqrt(317):.3e} d: "
      + ", ".join(f"dt/tau {dt}: {x:.4f}" for dt, x in speculative.items()))
c.check(all(speculative[dt] < 0.04 and speculative[dt] < touching[dt] / 5 for dt in STEPS[:-1]),
        "touching lattice, speculative contacts: within 4 % of dt/tau 4.5 at every dt/tau, and below a fifth "
        "of the difference without them (" + ", ".join(f"{speculative[dt]:.4f} against {touching[dt]:.4f}"
                                                       for dt in STEPS[:-1]) + ")")


def flow_elongation(extra, dt):
    """E (farthest pair) and the gyration aspect ratio after 5 strain units."""
    variables = {"dt": dt}
    variables.update(extra)
    out, _ = run_ok(FLOW, variables=variables)
    line = next(ln for ln in out.splitlines() if ln.startswith("FLOW "))
    words = line.split()
    c.check("atoms 317" in line and float(words[words.index("time") + 1]) == 5004.0,
            f"flow {extra} dt {dt}: 317 disks, 5 strain units")
    return float(words[words.index("E") + 1]), float(words[words.index("aspect") + 1])


def relative_to_finest(values):
    ref = values[STEPS[-1]]
    return {dt: abs(values[dt] - ref) / ref for dt in STEPS[:-1]}


for name, extra, bound in (("forces no", {}, None),
                           ("forces yes, centripetal yes", {"forces": "yes", "centripetal": "yes"}, 0.03),
                           ("compressed (press 0.8), forces, centripetal and speculative yes",
                            {"press": 0.8, "forces": "yes", "centripetal": "yes", "speculative": "yes"}, 0.03)):
    shapes = {dt: flow_elongation(extra, dt) for dt in STEPS}
    e1 = {dt: shapes[dt][0] - 1.0 for dt in STEPS}
    a1 = {dt: shapes[dt][1] - 1.0 for dt in STEPS}
    rel, rel_a = relative_to_finest(e1), relative_to_finest(a1)
    print(f"REPORT: smooth drag, {name}: E(5) - 1 = " + ", ".join(f"{e1[dt]:.6f} at dt/tau {dt}" for dt in STEPS)
          + "; relative difference from dt/tau 4.5: " + ", ".join(f"{rel[dt]:.4f}" for dt in STEPS[:-1]))
    print(f"REPORT: smooth drag, {name}: gyration aspect ratio - 1 = "
          + ", ".join(f"{a1[dt]:.6f} at dt/tau {dt}" for dt in STEPS)
          + "; relative difference from dt/tau 4.5: " + ", ".join(f"{rel_a[dt]:.4f}" for dt in STEPS[:-1]))
    if bound is not None:
        c.check(all(r < bound for r in rel_a.values()),
                f"smooth drag, {name}: gyration aspect ratio - 1 after 5 strain units within {bound:.0%} of "
                f"dt/tau 4.5 at every dt/tau ({', '.join(f'{r:.4f}' for r in rel_a.values())})")
c.finish()
