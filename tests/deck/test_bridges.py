"""fix binder/bridges: viscous liquid bridges integrated implicitly over the network.

1. two bridged discs after a normal and a tangential kick against the exact relaxation, at
   dt/tau = 0.1 and 40; 2. momentum and angular momentum (orbital plus spin) of a random
   bridged cluster (2D and 3D) to round-off, 1 and 2 ranks, newton on and off, and 1 vs 2
   ranks trajectories; 3. rupture on the first step whose gap exceeds s_c; 4. formation
   on the step the gap comes within 'form'; 5. a cluster across the periodic (Lees-Edwards)
   and processor boundaries, 1 vs 2 ranks; 6. restart; 7. virial; 8. capture of dry disks;
   9. contacts: the solve does not leave an overlapping bridged pair approaching; 10. nor a
   wet disk approaching a dry one it overlaps; 11. centripetal: a rigidly turning bridged
   pair keeps its separation; 12. speculative: two wet disks closing a gap meet without
   overlapping, 1 and 2 ranks (sections 5 and 6 also run with speculative contacts); 13.
   forces: a bridged pair pulled apart by constant forces separates at the steady rate
   (bad input: test_bad_inputs.py)."""
import math
import os
import random
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import PREAMBLE, Checks, read_dump, run_ok, thermo  # noqa: E402

c = Checks()


def head(dim=2, newton="on", cutoff=None, extra=""):
    cut = f" cutoff {cutoff}" if cutoff else ""
    return f"""{PREAMBLE}
units lj
dimension {dim}
atom_style sphere
atom_modify map array
boundary p p p
newton {newton}
comm_modify vel yes{cut}
{extra}
"""


def tail(dim=2, integ=None):
    fix2d = "fix 2d all enforce2d" if dim == 2 else ""
    if integ is None:
        integ = "fix move all nve/sphere disc" if dim == 2 else "fix move all nve/sphere"
    return f"""pair_style hard/overlap tolerance 1e-12 sweeps 1000
pair_coeff * * 0.0
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
{integ}
{fix2d}
"""


def write_data(path, atoms, dim, box=(-10, 10, -10, 10), tilt=None):
    """atoms: (id, diameter, density, x, y, z, vx, vy, vz, wx, wy, wz)"""
    zlo, zhi = (-0.5, 0.5) if dim == 2 else (box[0], box[1])
    lines = ["bridged cluster", "", f"{len(atoms)} atoms", "1 atom types", "",
             f"{box[0]} {box[1]} xlo xhi", f"{box[2]} {box[3]} ylo yhi", f"{zlo} {zhi} zlo zhi"]
    if tilt is not None:
        lines.append(f"{tilt} 0 0 xy xz yz")
    lines += ["", "Atoms # sphere", ""]
    lines += [f"{a[0]} 1 {a[1]!r} {a[2]!r} {a[3]!r} {a[4]!r} {a[5]!r}" for a in atoms]
    lines += ["", "Velocities", ""]
    lines += [f"{a[0]} " + " ".join(repr(v) for v in a[6:12]) for a in atoms]
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")


def workdir():
    return tempfile.mkdtemp(prefix="wetagg-bridges-", dir=os.getcwd())


# ---------------------------------------------------------------------------------------
# 1. Two bridged discs (touching, equal, m = 1, d = 1), constant law. Pair A (atoms 1, 2)
# gets a normal kick v0 on atom 2. Backward Euler with the end-of-step velocity: after the
# setup solve and n steps the separation has changed by v0 tau (1 - (1 + h)^-n),
# h = dt/tau, against the exact v0 tau (1 - exp(-t/tau)). Pair B (3, 4) gets a tangential
# kick: velocities -+v0/2 across the line of centres and spins -2 v0 each, so that its
# angular momentum is zero (it comes to rest: no rigid rotation is left to turn the pair)
# and the relative velocity of the contact point is g0 = (v_3 - v_4).t + a (w_3 + w_4) =
# -3 v0. Its effective inverse mass is 1/m_red + a^2/I_3 + a^2/I_4 = 2/m + 4/m = 3/m_red
# (a = R, I = m R^2/2): it relaxes with tau/3.
# ---------------------------------------------------------------------------------------
V0 = 0.1
TAU = 0.1
I_DISC = 0.5 * 1.0 * 0.5 ** 2


def pair_run(h, steps, extra=""):
    dt = h * TAU
    deck = head(cutoff=3.0) + f"""region box block -10 10 -10 10 -0.5 0.5 units box
create_box 1 box
create_atoms 1 single 0 0 0 units box
create_atoms 1 single 1 0 0 units box
create_atoms 1 single 3 5 0 units box
create_atoms 1 single 4 5 0 units box
set group all diameter 1.0
set group all mass 1.0
group a2 id 2
group b3 id 3
group b4 id 4
velocity a2 set {V0} 0 0
velocity b3 set 0 {-V0 / 2} 0
velocity b4 set 0 {V0 / 2} 0
set group b3 omega 0 0 {-2 * V0}
set group b4 omega 0 0 {-2 * V0}
{tail()}
fix br all binder/bridges law constant tau {TAU} form 1e-9 {extra}
timestep {dt}
compute pa all property/atom omegaz
"""
    for i in (1, 2, 3, 4):
        deck += f"""variable x{i} equal x[{i}]
variable y{i} equal y[{i}]
variable u{i} equal vx[{i}]
variable v{i} equal vy[{i}]
variable wz{i} atom (id=={i})*c_pa
compute w{i} all reduce sum v_wz{i}
"""
    cols = " ".join(f"v_x{i} v_y{i} v_u{i} v_v{i} c_w{i}" for i in (1, 2, 3, 4))
    deck += f"""thermo_style custom step {cols} f_br[1] f_br[4]
thermo_modify norm no format float %.17g
thermo 1
run {steps}
"""
    out, _ = run_ok(deck)
    return thermo(out)


def ke(r):
    return sum(0.5 * (r[f"v_u{i}"] ** 2 + r[f"v_v{i}"] ** 2) + 0.5 * I_DISC * r[f"c_w{i}"] ** 2 for i in (1, 2, 3, 4))


def lz_b(r):
    """angular momentum of pair B about the origin, orbital plus spin"""
    return sum(r[f"v_x{i}"] * r[f"v_v{i}"] - r[f"v_y{i}"] * r[f"v_u{i}"] + I_DISC * r[f"c_w{i}"] for i in (3, 4))


KE0 = 0.5 * V0 ** 2 + 2 * 0.5 * (V0 / 2) ** 2 + 2 * 0.5 * I_DISC * (2 * V0) ** 2
LZ0 = 3 * (-V0 / 2) + 4 * (V0 / 2) + 2 * I_DISC * (-2 * V0)    # x3 = 3, x4 = 4 (vx = 0): zero

for h, steps in ((0.1, 100), (40.0, 12)):
    rows = pair_run(h, steps)
    dt = h * TAU
    # normal: separation change
    worst, first = 0.0, None
    for r in rows[1:]:
        t = r["Step"] * dt
        disp = (r["v_x2"] - r["v_x1"]) - 1.0
        exact = V0 * TAU * (1.0 - math.exp(-t / TAU))
        if r["Step"] == 1:
            first = disp / exact
        if t > 5 * TAU and (h < 1 or r["Step"] >= 2):
            worst = max(worst, abs(disp / exact - 1.0))
    be_first = (1.0 - 1.0 / (1.0 + h)) / (1.0 - math.exp(-h))
    ok = worst < 0.01
    if h > 1:
        ok = ok and abs(first - be_first) < 1e-12
    c.check(ok, f"normal kick, dt/tau = {h}: separation change within {100 * worst:.3f} % of "
            f"v0 tau (1 - exp(-t/tau)) for t > 5 tau" + (f" from step 2; step 1 is {first:.12f} of "
            f"it (backward Euler: 1 - 1/(1+dt/tau) = {be_first:.12f})" if h > 1 else ""))

    # tangential: slip of the contact point, the integral of the tangential relative
    # velocity g_t = (v_3 - v_4).t + a_3 w_3 + a_4 w_4 (t = z x n, a = r/2)
    def g_t(r):
        dx, dy = r["v_x4"] - r["v_x3"], r["v_y4"] - r["v_y3"]
        rr = math.hypot(dx, dy)
        tx, ty = -dy / rr, dx / rr
        return (r["v_u3"] - r["v_u4"]) * tx + (r["v_v3"] - r["v_v4"]) * ty + 0.5 * rr * (r["c_w3"] + r["c_w4"])

    taut = TAU / 3.0
    g0 = -3.0 * V0
    slip, worst_t, first_t = 0.0, 0.0, None
    for k in range(1, len(rows)):
        slip += g_t(rows[k - 1]) * dt    # the drift of step k uses the velocities after step k-1
        t = rows[k]["Step"] * dt
        exact = g0 * taut * (1.0 - math.exp(-t / taut))
        if k == 1:
            first_t = slip / exact
        if t > 5 * TAU and (h < 1 or k >= 2):
            worst_t = max(worst_t, abs(slip / exact - 1.0))
    ht = dt / taut
    be_first_t = (1.0 - 1.0 / (1.0 + ht)) / (1.0 - math.exp(-ht))
    last = rows[-1]
    rest = max(abs(last["c_w3"]), abs(last["c_w4"])) / (2 * V0)
    dlz = max(abs(lz_b(r) - LZ0) for r in rows)
    ok = worst_t < 0.01 and rest < 1e-6 and dlz < 1e-15
    if h > 1:
        ok = ok and abs(first_t - be_first_t) < 1e-12
    c.check(ok, f"tangential kick, dt/tau = {h}: slip within {100 * worst_t:.3f} % of g0 (tau/3) "
            f"(1 - exp(-3t/tau)) for t > 5 tau" + (f" from step 2; step 1 is {first_t:.12f} of it (backward "
            f"Euler {be_first_t:.12f})" if h > 1 else "") + f"; spins at the end {rest:.1e} of the initial, "
            f"angular momentum drift {dlz:.1e}")
    diss = last["f_br[4]"]
    gap = abs(KE0 - ke(last) - diss) / KE0
    c.check(gap < 1e-12, f"dt/tau = {h}: energy dissipated {diss:.12f} = kinetic energy lost "
            f"{KE0 - ke(last):.12f} (translation and spin; gap {gap:.1e} of the initial)")


# tangential no: the same kicks; a bridge without tangential part exerts no torque at all,
# so the spins of pair B keep their initial value exactly
rows = pair_run(0.1, 20, "tangential no")
w3, w4 = rows[-1]["c_w3"], rows[-1]["c_w4"]
c.check(w3 == -2 * V0 and w4 == -2 * V0 and rows[-1]["v_x2"] - rows[-1]["v_x1"] > 1.0,
        f"tangential no: spins of the tangentially kicked pair stay {w3!r}, {w4!r} (set {-2 * V0!r}) "
        f"over 20 steps; the normal part still acts")

# lubrication law, two touching discs (m = 1, d = 1: R* = 1/4, m_red = 1/2) kicked apart
# at v0: m_red dv/ds = -c_n(s), c_n = k/max(s, hmin), k = 6 pi mu R*^2. Below hmin the
# coefficient is constant (v falls by k/m_red up to s = hmin), beyond it
# v = v1 - (k/m_red) ln(s/hmin): the pair stops at s = hmin exp(m_red v1/k),
# v1 = v0 - k/m_red. With k/m_red = v0/2: s_end = e hmin. The backward-Euler recurrence
# (drift, then v -> v/(1 + dt c_n(s)/m_red)) is also iterated here: the fix must follow it
# to round-off.
LV0, HMIN = 0.1, 0.01
K = 0.5 * LV0 / 2
MU = K / (6 * math.pi * 0.25 ** 2)
LDT, LSTEPS = 0.002, 6000
deck = head(cutoff=3.0) + f"""region box block -10 10 -10 10 -0.5 0.5 units box
create_box 1 box
create_atoms 1 single 0 0 0 units box
create_atoms 1 single 1 0 0 units box
set group all diameter 1.0
set group all mass 1.0
group a2 id 2
velocity a2 set {LV0!r} 0 0
{tail()}
fix br all binder/bridges law lubrication viscosity {MU!r} hmin {HMIN} form 1e-9 tangential no
timestep {LDT}
variable gap equal x[2]-x[1]-1.0
thermo_style custom step v_gap f_br[1]
thermo_modify norm no format float %.17g
thermo {LSTEPS}
run {LSTEPS}
"""
out, _ = run_ok(deck)
got = thermo(out)[-1]["v_gap"]
s_be = 0.0
v_be = LV0 / (1 + LDT * (K / max(s_be, HMIN)) / 0.5)
for _ in range(LSTEPS):
    s_be += v_be * LDT
    v_be /= 1 + LDT * (K / max(s_be, HMIN)) / 0.5
s_end = HMIN * math.e
c.check(abs(got / s_end - 1) < 0.01 and abs(got - s_be) < 1e-12,
        f"lubrication law: a pair kicked apart stops at gap {got:.9f}, analytic e hmin = {s_end:.9f} "
        f"({100 * (got / s_end - 1):+.3f} %), backward-Euler recurrence {s_be:.12f}")


# ---------------------------------------------------------------------------------------
# 2. A random bridged cluster: square lattice, diameters 0.96-1.0 (gaps 0-0.04, all within
# form 0.05), jittered, random velocities and spins, e = 0 collisions among its members.
# ---------------------------------------------------------------------------------------
CG_TOL = 1e-12


def cluster_atoms(dim, n, centre, seed, spacing=1.0, dmin=0.96, jitter=0.01, vscale=0.5, wscale=0.5):
    rng = random.Random(seed)
    atoms, tag = [], 0
    nz = n[2] if dim == 3 else 1
    for k in range(nz):
        for j in range(n[1]):
            for i in range(n[0]):
                tag += 1
                d = rng.uniform(dmin, 1.0)
                p = [centre[0] + (i - (n[0] - 1) / 2) * spacing + rng.uniform(-jitter, jitter),
                     centre[1] + (j - (n[1] - 1) / 2) * spacing + rng.uniform(-jitter, jitter),
                     (centre[2] + (k - (nz - 1) / 2) * spacing + rng.uniform(-jitter, jitter)) if dim == 3 else 0.0]
                v = [rng.gauss(0, vscale), rng.gauss(0, vscale), rng.gauss(0, vscale) if dim == 3 else 0.0]
                w = ([rng.gauss(0, wscale) for _ in range(3)] if dim == 3 else [0.0, 0.0, rng.gauss(0, wscale)])
                atoms.append((tag, d, rng.uniform(0.8, 1.2), *p, *v, *w))
    # IDs in random order: a bridge is held by the owner of the smaller ID, so bridges across
    # a processor boundary are held on both sides and use ghost velocities on both
    ids = list(range(1, tag + 1))
    rng.shuffle(ids)
    return [(ids[k], *a[1:]) for k, a in enumerate(atoms)]


def momentum_deck(dim, data, newton, tau, steps, extra_fix="", integ=None):
    inertia = 0.5 if dim == 2 else 0.4
    return head(dim=dim, newton=newton) + f"""read_data {data}
{tail(dim, integ)}
fix br all binder/bridges law constant tau {tau} form 0.05 tolerance {CG_TOL} {extra_fix}
compute pa all property/atom xu yu zu omegax omegay omegaz radius
variable I atom {inertia}*mass*c_pa[7]^2
variable px atom mass*vx
variable py atom mass*vy
variable pz atom mass*vz
variable Lx atom mass*(c_pa[2]*vz-c_pa[3]*vy)+v_I*c_pa[4]
variable Ly atom mass*(c_pa[3]*vx-c_pa[1]*vz)+v_I*c_pa[5]
variable Lz atom mass*(c_pa[1]*vy-c_pa[2]*vx)+v_I*c_pa[6]
variable sp atom mass*sqrt(vx^2+vy^2+vz^2)
variable sl atom mass*sqrt(c_pa[1]^2+c_pa[2]^2+c_pa[3]^2)*sqrt(vx^2+vy^2+vz^2)+v_I*sqrt(c_pa[4]^2+c_pa[5]^2+c_pa[6]^2)
compute sums all reduce sum v_px v_py v_pz v_Lx v_Ly v_Lz v_sp v_sl
compute coll all pair hard/overlap
thermo_style custom step c_sums[1] c_sums[2] c_sums[3] c_sums[4] c_sums[5] c_sums[6] c_sums[7] c_sums[8] f_br[1] f_br[5] f_br[6] c_coll[1]
thermo_modify norm no format float %.17g
thermo 1
dump d all custom {steps} final.dump id x y z vx vy vz omegax omegay omegaz
dump_modify d sort id format float %.17g
timestep 0.01
run {steps}
"""


def dump_diff(a, b):
    return max(abs(x - y) for i in a for x, y in zip(a[i], b[i]))


for dim, n, variants in ((2, (7, 7, 1), (("on", 1), ("off", 1), ("on", 2), ("off", 2))),
                         (3, (4, 4, 3), (("on", 1), ("on", 2)))):
    wd = workdir()
    data = os.path.join(wd, f"cluster{dim}.data")
    # centred across x = 0 (the processor boundary on 2 ranks), away from the origin in y
    write_data(data, cluster_atoms(dim, n, (0.3, 2.0, 0.4), 4242 + dim), dim)
    dumps = {}
    for newton, np_ in variants:
        out, w = run_ok(momentum_deck(dim, data, newton, 0.0025, 100), nprocs=np_)
        rows = thermo(out)
        r0 = rows[0]
        pscale, lscale = r0["c_sums[7]"], r0["c_sums[8]"]
        dp = max(abs(r[f"c_sums[{k}]"] - r0[f"c_sums[{k}]"]) for r in rows for k in (1, 2, 3)) / pscale
        dl = max(abs(r[f"c_sums[{k}]"] - r0[f"c_sums[{k}]"]) for r in rows for k in (4, 5, 6)) / lscale
        ncoll = sum(r["c_coll[1]"] for r in rows)
        iters = max(r["f_br[5]"] for r in rows)
        c.check(dp < 1e-12 and dl < 1e-12 and rows[0]["f_br[1]"] > 0,
                f"{dim}D cluster of {len(cluster_atoms(dim, n, (0, 0, 0), 1))}, newton {newton}, {np_} rank(s), "
                f"{rows[0]['f_br[1]']:.0f} bridges, {ncoll:.0f} collisions, up to {iters:.0f} CG iterations: "
                f"momentum drift {dp:.1e}, angular momentum drift {dl:.1e} (relative to sum m|v| and "
                f"sum m|x||v| + I|w|) over 100 steps")
        dumps[(newton, np_)] = read_dump(os.path.join(w, "final.dump"))[1]
    for newton in ("on", "off"):
        if (newton, 2) in dumps:
            d = dump_diff(dumps[(newton, 1)], dumps[(newton, 2)])
            # 1 and 2 ranks differ by round-off in the dot products; CG stops at a relative
            # residual of 1e-12, so the impulses can differ by about that fraction of the
            # relative velocities (order 1) at most, over 100 steps of 0.01
            c.check(d < 1e-11, f"{dim}D cluster, newton {newton}: 1 vs 2 ranks after 100 steps differ by "
                    f"{d:.1e} (x, v, omega; CG tolerance {CG_TOL})")
    d = dump_diff(dumps[("on", 1)], dumps[("off", 1)]) if ("off", 1) in dumps else None
    if d is not None:
        c.check(d < 1e-11, f"{dim}D cluster: newton on vs off differ by {d:.1e}")


# together with fix binder/stokes (which then integrates the group, the bridges acting in
# post_force): momentum to round-off, 1 and 2 ranks alike. Angular momentum is printed, not
# asserted: fix binder/stokes alone drifts by some 1e-6 here (it rotates the rigid part
# by omega dt but leaves the relaxing rest U_R unrotated, which changes sum m x x v at
# order omega dt |r| |U_R|), and the bridges do not change that
wd = workdir()
data = os.path.join(wd, "cluster_stokes.data")
write_data(data, cluster_atoms(2, (7, 7, 1), (0.3, 2.0, 0.4), 4244), 2)
stokes = {}
for label, np_, bridges in (("bridges", 1, True), ("bridges", 2, True), ("stokes alone", 1, False)):
    deck = momentum_deck(2, data, "on", 0.0025, 100, integ="fix drag all binder/stokes tau 0.05")
    if not bridges:
        deck = deck.replace("fix br all binder/bridges", "# fix br all binder/bridges").replace(
            " f_br[1] f_br[5] f_br[6]", "")
    out, w = run_ok(deck, nprocs=np_)
    rows = thermo(out)
    r0 = rows[0]
    dp = max(abs(r[f"c_sums[{k}]"] - r0[f"c_sums[{k}]"]) for r in rows for k in (1, 2)) / r0["c_sums[7]"]
    dl = max(abs(r["c_sums[6]"] - r0["c_sums[6]"]) for r in rows) / r0["c_sums[8]"]
    stokes[(label, np_)] = (dp, dl, read_dump(os.path.join(w, "final.dump"))[1])
d = dump_diff(stokes[("bridges", 1)][2], stokes[("bridges", 2)][2])
dps = [stokes[k][0] for k in stokes]
c.check(max(dps) < 1e-12 and d < 1e-11,
        f"with fix binder/stokes integrating the group: momentum drift {max(dps):.1e} (1 and 2 ranks), "
        f"1 vs 2 ranks differ by {d:.1e}; angular momentum drift {stokes[('bridges', 1)][1]:.1e} with the "
        f"bridges, {stokes[('stokes alone', 1)][1]:.1e} with binder/stokes alone")


# ---------------------------------------------------------------------------------------
# 3. and 4. Rupture and formation, constant law, two pairs far apart.
# Pair A (1, 2) touching, kicked apart with v0 = 1: its gap tends to v0 tau = 0.1, passing
# s_c = 0.05 at step 8 (h = 0.1). Pair B (3, 4) starts 0.4 apart, approaching at 0.9, no
# bridge; it forms one on the first step whose gap is within form = 0.02. The gaps are
# those after the step's drift, where the fix looks (the positions in that step's thermo
# line).
# ---------------------------------------------------------------------------------------
def topology_deck(extra_run=""):
    return head(cutoff=3.0) + f"""region box block -10 10 -10 10 -0.5 0.5 units box
create_box 1 box
create_atoms 1 single 0 0 0 units box
create_atoms 1 single 1 0 0 units box
create_atoms 1 single 3 5 0 units box
create_atoms 1 single 4.4 5 0 units box
set group all diameter 1.0
set group all mass 1.0
group a2 id 2
group b3 id 3
velocity a2 set 1.0 0 0
velocity b3 set 0.9 0 0
{tail()}
fix br all binder/bridges law constant tau 0.1 rupture 0.05 form 0.02
timestep 0.01
variable ga equal x[2]-x[1]-1.0
variable gb equal x[4]-x[3]-1.0
thermo_style custom step v_ga v_gb f_br[1] f_br[2] f_br[3]
thermo_modify norm no format float %.17g
thermo 1
{extra_run}
run 60
"""


out, _ = run_ok(topology_deck())
rows = thermo(out)
gap_a = {int(r["Step"]): r["v_ga"] for r in rows}
gap_b = {int(r["Step"]): r["v_gb"] for r in rows}
first_over = min(s for s, g in gap_a.items() if g > 0.05)
first_within = min(s for s, g in gap_b.items() if g <= 0.02)
count = {int(r["Step"]): r["f_br[1]"] for r in rows}
rupt = {int(r["Step"]): r["f_br[2]"] for r in rows}
form = {int(r["Step"]): r["f_br[3]"] for r in rows}
# pair A's bridge exists up to first_over - 1; pair B's from first_within on
expect = {s: (1 if s < first_over else 0) + (1 if s >= first_within else 0) for s in count}
ok = all(count[s] == expect[s] for s in count) and rupt[first_over] == 1 and rupt[first_over - 1] == 0
c.check(ok and first_over == 8, f"rupture: pair A's gap {gap_a[first_over - 1]:.6f} at step {first_over - 1}, "
        f"{gap_a[first_over]:.6f} at step {first_over} (s_c = 0.05): the bridge breaks on step "
        f"{first_over} and not before (ruptures {rupt[first_over - 1]:.0f} -> {rupt[first_over]:.0f})")
c.check(ok and form[first_within] == 1 and form[first_within - 1] == 0 and gap_b[0] > 0.02,
        f"formation: pair B's gap {gap_b[first_within - 1]:.6f} at step {first_within - 1}, "
        f"{gap_b[first_within]:.6f} at step {first_within} (form = 0.02): the bridge forms on step "
        f"{first_within} (formations {form[first_within - 1]:.0f} -> {form[first_within]:.0f}), "
        f"bridge count right on all {len(count)} steps")
# after the rupture pair A flies apart at constant speed: its velocity is not damped any more
va = (gap_a[60] - gap_a[59]) / 0.01
va0 = (gap_a[first_over + 2] - gap_a[first_over + 1]) / 0.01
c.check(abs(va - va0) < 1e-12 and va > 0, f"after the rupture pair A separates at a constant {va:.9f}")


# ---------------------------------------------------------------------------------------
# 5. A bridged cluster straddling the periodic y boundary (Lees-Edwards: fix deform xy
# erate remap v) and the processor boundary: the same trajectory on 1 and 2 ranks.
# ---------------------------------------------------------------------------------------
def shear_deck(data, extra=""):
    return head(cutoff=2.0) + f"""read_data {data}
{tail()}
velocity all ramp vx -3.0 3.0 y -6 6 sum yes units box
fix shear all deform 1 xy erate 0.5 remap v flip yes
fix br all binder/bridges law constant tau 0.05 form 0.05 rupture 0.055 tolerance {CG_TOL}{extra}
compute pa all property/atom omegaz
variable sp atom mass*sqrt(vx^2+vy^2)
compute sums all reduce sum v_sp
thermo_style custom step f_br[1] f_br[2] f_br[3] f_br[5] c_sums
thermo_modify norm no format float %.17g
thermo 50
dump d all custom 200 final.dump id x y vx vy omegaz
dump_modify d sort id format float %.17g
timestep 0.01
run 200
"""


wd = workdir()
data = os.path.join(wd, "straddle.data")
# 6 x 6 cluster centred on the box corner (0 +- 6 in x, on the y boundary): it wraps in y
atoms = cluster_atoms(2, (6, 6, 1), (0.0, 6.0, 0.0), 777, vscale=0.3)
wrapped = []
for a in atoms:
    y = a[4] - 12.0 if a[4] >= 6.0 else a[4]
    wrapped.append((*a[:4], y, *a[5:]))
write_data(data, wrapped, 2, box=(-6, 6, -6, 6), tilt=0.0)
for extra in ("", " speculative yes"):
    res = {}
    for np_ in (1, 2):
        out, w = run_ok(shear_deck(data, extra), nprocs=np_)
        rows = thermo(out)
        res[np_] = (rows, read_dump(os.path.join(w, "final.dump"))[1])
    d = dump_diff(res[1][1], res[2][1])
    r1, r2 = res[1][0], res[2][0]
    same_counts = all(a[k] == b[k] for a, b in zip(r1, r2) for k in ("f_br[1]", "f_br[2]", "f_br[3]"))
    c.check(d < 1e-11 and same_counts and r1[0]["f_br[1]"] > 50 and r1[-1]["f_br[2]"] > 0,
            f"cluster across the Lees-Edwards boundary and the processor boundary{extra}: {r1[0]['f_br[1]']:.0f} "
            f"bridges at start, {r1[-1]['f_br[1]']:.0f} after 200 steps ({r1[-1]['f_br[2]']:.0f} ruptured, "
            f"{r1[-1]['f_br[3]']:.0f} formed); 1 vs 2 ranks differ "
            f"by {d:.1e}, counts identical")


# ---------------------------------------------------------------------------------------
# 6. Restart: 2N steps against N + write_restart + read_restart in a fresh lmp + N.
# A cluster with gaps of 0.02 (slow: no contacts, so the restarted run's setup has no
# collision to do), a pair that ruptures and one that forms in the second half:
# tau = 0.5, h = 0.02; pair 26-27 kicked apart at 0.1: gap 0.05 (1 - 1.02^-n) passes
# s_c = 0.04 at step 82; pair 28-29 closes at 0.5 from a gap of 0.4825, forms at step 91.
# ---------------------------------------------------------------------------------------
N = 60
wd = workdir()
data = os.path.join(wd, "restart.data")
atoms = cluster_atoms(2, (5, 5, 1), (0.0, 0.0, 0.0), 99, spacing=1.02, dmin=1.0, jitter=0.0, vscale=0.02,
                      wscale=0.02)
atoms += [(26, 1.0, 1.0, 5.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
          (27, 1.0, 1.0, 6.0, 5.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0),
          (28, 1.0, 1.0, -6.0, -5.0, 0.0, 0.25, 0.0, 0.0, 0.0, 0.0, 0.0),
          (29, 1.0, 1.0, -4.5175, -5.0, 0.0, -0.25, 0.0, 0.0, 0.0, 0.0, 0.0)]
write_data(data, atoms, 2)
FIXES = f"""{tail()}
fix br all binder/bridges law constant tau 0.5 rupture 0.04 form 0.03 tolerance 1e-10{{extra}}
timestep 0.01
thermo_style custom step f_br[1] f_br[2] f_br[3] f_br[4]
thermo_modify norm no format float %.17g
thermo {N}
"""
final = f"""dump d all custom {2 * N} final.dump id x y vx vy omegaz
dump_modify d sort id format float %.17g
"""
for np_, extra in ((1, ""), (2, ""), (1, " speculative yes"), (2, " speculative yes")):
    fixes = FIXES.replace("{extra}", extra)
    out_full, wfull = run_ok(head(cutoff=2.0) + f"read_data {data}\n" + fixes + f"run {N}\n" + final + f"run {N}\n",
                             workdir=workdir(), nprocs=np_)
    out_a, wsplit = run_ok(head(cutoff=2.0) + f"read_data {data}\n" + fixes +
                           f"run {N}\nwrite_restart half.restart\n", workdir=workdir(), nprocs=np_)
    # the atom map and comm_modify (vel yes, cutoff) come from the restart file
    second = f"""{PREAMBLE}
read_restart half.restart
{fixes}{final}run {N}
"""
    out_b, _ = run_ok(second, workdir=wsplit, nprocs=np_)
    full, split = read_dump(os.path.join(wfull, "final.dump"))[1], read_dump(os.path.join(wsplit, "final.dump"))[1]
    d = dump_diff(full, split)
    tf, tb = thermo(out_full)[-1], thermo(out_b)[-1]
    counters = all(tf[k] == tb[k] for k in ("f_br[1]", "f_br[2]", "f_br[3]", "f_br[4]"))
    th = thermo(out_a)[-1]    # at the restart point: the rupture and the formation are still to come
    later = th["f_br[2]"] < tf["f_br[2]"] and th["f_br[3]"] < tf["f_br[3]"]
    c.check(d == 0.0 and counters and later,
            f"restart after {N} of {2 * N} steps, {np_} rank(s){extra}: positions, velocities, spins bit-identical "
            f"(max difference {d:.1e}); bridges {tf['f_br[1]']:.0f}/{tb['f_br[1]']:.0f}, ruptures "
            f"{th['f_br[2]']:.0f} at the restart, {tf['f_br[2]']:.0f}/{tb['f_br[2]']:.0f} at the end, formations "
            f"{th['f_br[3]']:.0f}, {tf['f_br[3]']:.0f}/{tb['f_br[3]']:.0f}, dissipation "
            f"{tf['f_br[4]']!r}/{tb['f_br[4]']!r}")


# bad input, including a partner lost beyond the ghost cutoff on 2 ranks:
# tests/deck/test_bad_inputs.py
# ---------------------------------------------------------------------------------------
# 7. Virial: the bridges' impulses over a step are pair forces, so with no other force
# (pair_style zero) the global virial must equal sum_i xu_i (x) m_i (v1_i - v0_i) / dt over
# the step (unwrapped positions, the cluster contiguous in them), component by component
# (xy = sum x F_y); compute stress/atom must sum to minus it; fix_modify virial no removes
# it. A 5 x 4 cluster across the periodic x boundary, 1 rank and 2 ranks (processors 2 1 1:
# bridges across the processor boundary, whose ghost ends' per-atom halves go to their owners).
# ---------------------------------------------------------------------------------------
def virial_deck(data, virial="yes"):
    return head(extra="") + f"""read_data {data}
pair_style zero 1.5
pair_coeff * *
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
fix move all nve/sphere disc
fix 2d all enforce2d
fix br all binder/bridges law constant tau 0.05 form 0.05 tolerance 1e-13
fix_modify br virial {virial}
compute p all pressure NULL virial
compute sa all stress/atom NULL virial
compute ss all reduce sum c_sa[1] c_sa[2] c_sa[4]
variable area equal lx*ly
thermo_style custom step c_p[1] c_p[2] c_p[4] c_ss[1] c_ss[2] c_ss[3] v_area f_br[1]
thermo_modify norm no format float %.17g
thermo 1
timestep 0.01
run 0
write_dump all custom before.dump id xu yu vx vy mass modify sort id format float %.17g
run 1
write_dump all custom after.dump id xu yu vx vy mass modify sort id format float %.17g
"""


wd = workdir()
data = os.path.join(wd, "virial.data")
write_data(data, cluster_atoms(2, (5, 4, 1), (9.6, 0.0, 0.0), 11), 2)
for nprocs, virial in ((1, "yes"), (2, "yes"), (1, "no")):
    deck = virial_deck(data, virial)
    if nprocs == 2:
        deck = deck.replace("atom_style sphere", "atom_style sphere\nprocessors 2 1 1", 1)
    out, rdir = run_ok(deck, workdir=tempfile.mkdtemp(dir=wd), nprocs=nprocs)
    row = thermo(out)[-1]
    _, before = read_dump(os.path.join(rdir, "before.dump"))
    _, after = read_dump(os.path.join(rdir, "after.dump"))
    dt = 0.01
    w = {"xx": 0.0, "yy": 0.0, "xy": 0.0}
    for i, (xu, yu, vx, vy, m) in after.items():
        fx, fy = m * (vx - before[i][2]) / dt, m * (vy - before[i][3]) / dt
        w["xx"] += xu * fx
        w["yy"] += yu * fy
        w["xy"] += xu * fy
    area = row["v_area"]
    got = {"xx": row["c_p[1]"] * area, "yy": row["c_p[2]"] * area, "xy": row["c_p[4]"] * area}
    per_atom = {"xx": -row["c_ss[1]"], "yy": -row["c_ss[2]"], "xy": -row["c_ss[3]"]}
    scale = max(abs(v) for v in w.values())
    if virial == "yes":
        err = max(abs(got[k] - w[k]) for k in w) / scale
        err_atom = max(abs(per_atom[k] - w[k]) for k in w) / scale
        c.check(scale > 1e-3 and err < 1e-9 and err_atom < 1e-9,
                f"virial, {nprocs} rank(s), {row['f_br[1]']:.0f} bridges: pressure x area "
                f"{got['xx']:.6g} {got['yy']:.6g} {got['xy']:.6g} against sum x (x) m dv/dt "
                f"{w['xx']:.6g} {w['yy']:.6g} {w['xy']:.6g} (relative {err:.1e}; stress/atom {err_atom:.1e})")
    else:
        c.check(scale > 1e-3 and max(abs(v) for v in got.values()) == 0.0 and max(abs(v) for v in per_atom.values()) == 0.0,
                f"fix_modify virial no: pressure and stress/atom without the bridges ({got['xx']:.3g}, {per_atom['xx']:.3g})")


# 8. Capture (optional, 'capture 2 2'): a dry disk (type 1, integrated by the dry phase's fix
# nve) overlapping two bridged disks after its collision joins the group, takes type 2,
# leaves the dry integrator's group and is bridged to both in the same step; a dry disk
# overlapping one wet disk is not captured. The captured disk sits on the processor
# boundary (x = 0) between its two partners, so on 2 ranks the owner of partner 1 bridges
# it through its ghost, whose new mask it must be sent. Momentum kept; the count, the group
# and the type survive a restart.
CAPTURE_FIXES = """pair_style hard/overlap tolerance 1e-12 sweeps 1000
pair_coeff * * 0.0
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
group wet type 2
group dry type 1
fix move dry nve
fix wetmove wet nve/sphere disc
fix br wet binder/bridges law constant tau 0.05 form 1e-6 capture 2 2
fix 2d all enforce2d
compute p all reduce sum vx vy
variable nwet equal count(wet)
variable ndry equal count(dry)
thermo_style custom step c_p[1] c_p[2] v_nwet v_ndry f_br[1] f_br[3] f_br[9]
thermo_modify format float %22.15e norm no
thermo 1
"""


def capture_deck(nprocs):
    layout = "processors 2 1 1\n" if nprocs == 2 else ""
    return head(extra=layout) + """region box block -6 6 -6 6 -0.5 0.5 units box
create_box 2 box
create_atoms 2 single -0.5 0.0 0.0 units box
create_atoms 2 single 0.5 0.0 0.0 units box
create_atoms 2 single 3.9 0.0 0.0 units box
create_atoms 1 single 0.0 0.84 0.0 units box
create_atoms 1 single 3.0 0.0 0.0 units box
set group all diameter 1.0
set group all mass 1.0
set atom 4 vx 0.05 vy -0.3
set atom 5 vx 0.1
""" + CAPTURE_FIXES + """timestep 0.01
run 3
run 2
write_restart cap.restart
"""


for np_ in (1, 2):
    out, wcap = run_ok(capture_deck(np_), workdir=workdir(), nprocs=np_)
    rows = thermo(out)
    end = rows[-1]
    drift = max(abs(r[k] - rows[0][k]) for r in rows for k in ("c_p[1]", "c_p[2]"))
    first = next((r for r in rows if r["f_br[9]"] > 0), None)
    c.check(rows[0]["f_br[1]"] == 1 and end["v_nwet"] == 4 and end["v_ndry"] == 1 and end["f_br[9]"] == 1
            and end["f_br[1]"] == 3 and end["f_br[3]"] == 2 and first is not None and first["f_br[1]"] == 3
            and drift < 1e-14,
            f"capture 2 on {np_} rank(s): group {end['v_nwet']:.0f} (from 3), dry {end['v_ndry']:.0f} (from 2), "
            f"captured {end['f_br[9]']:.0f}, bridges {rows[0]['f_br[1]']:.0f} -> {end['f_br[1]']:.0f} "
            f"({end['f_br[3]']:.0f} formed, {first['f_br[1]'] if first else 0:.0f} on the capture step "
            f"{first['Step'] if first else -1:.0f}); momentum drift {drift:.1e}")
    if np_ == 2:
        reread = PREAMBLE + """read_restart cap.restart
""" + CAPTURE_FIXES.replace("group wet type 2\ngroup dry type 1\n", "") + """group t2 type 2
variable nt2 equal count(t2)
thermo_style custom step f_br[1] f_br[9] v_nwet v_nt2
thermo_modify norm no
run 1
"""
        r = thermo(run_ok(reread, workdir=wcap)[0])[-1]
        c.check(r["f_br[9]"] == 1 and r["v_nwet"] == 4 and r["v_nt2"] == 4 and r["f_br[1]"] == 3,
                f"capture after restart: count {r['f_br[9]']:.0f}, group {r['v_nwet']:.0f}, type 2 {r['v_nt2']:.0f}, "
                f"bridges {r['f_br[1]']:.0f}")


# 9. Contacts (off by default). Three bridged disks in a row (d = m = 1, tau = 0.05, dt = 0.01, form 0.06):
# A (x = -0.5) and B (0.45) overlap by 0.05, B and C (1.5) are 0.05 apart; C moves towards
# B at 1. No pair approaches while overlapping, so the collisions do nothing; the bridge
# solve pushes B through the B-C bridge towards A. With 'contacts yes' the
# A-B pair, as a contact, is not left approaching: it ends with v_A = v_B (held, output
# 10 = 1) and the three disks move as an e = 0 collision plus the B-C bridge would have
# them: the A-B impulse does no viscous work. With 'contacts no' A-B is left approaching
# (the creep of doc/fix_binder_bridges.rst). The processor boundary (x = 0, 2 ranks)
# separates A from B. Momentum -1 either way.
def row_of_discs(xs, nprocs):
    """unit discs (d = m = 1) at x = xs on the x axis of a 12 x 12 box; on 2 ranks the
    processor boundary is x = 0 (sections 9, 10, 12, 13)"""
    layout = "processors 2 1 1\n" if nprocs == 2 else ""
    atoms = "".join(f"create_atoms 1 single {x} 0.0 0.0 units box\n" for x in xs)
    return head(extra=layout) + f"""region box block -6 6 -6 6 -0.5 0.5 units box
create_box 1 box
{atoms}set group all diameter 1.0
set group all mass 1.0
"""


def contacts_deck(flag, nprocs, dry=False):
    """the row of three disks; dry: A is not in the fix's group (section 10)"""
    opt = "" if flag is None else f" contacts {flag}"
    group = "group wet id 2 3\n" if dry else ""
    return row_of_discs((-0.5, 0.45, 1.5), nprocs) + f"""set atom 3 vx -1.0
{group}{tail()}
fix br {"wet" if dry else "all"} binder/bridges law constant tau 0.05 form 0.06 tolerance 1e-13{opt}
timestep 0.01
variable u1 equal vx[1]
variable u2 equal vx[2]
variable u3 equal vx[3]
compute p all reduce sum vx vy
thermo_style custom step v_u1 v_u2 v_u3 c_p[1] f_br[1] f_br[10]
thermo_modify norm no format float %.17g
thermo 1
run 2
"""

for flag, nprocs in (("yes", 1), ("yes", 2), (None, 1), ("no", 1)):
    rows = thermo(run_ok(contacts_deck(flag, nprocs), workdir=workdir(), nprocs=nprocs)[0])
    approach = max(r["v_u1"] - r["v_u2"] for r in rows)
    drift = max(abs(r["c_p[1]"] + 1.0) for r in rows)
    held = [r["f_br[10]"] for r in rows]
    label = f"contacts {flag or 'default (no)'} on {nprocs} rank(s)"
    if flag != "yes":
        c.check(approach > 0.05 and all(h == 0 for h in held) and drift < 1e-14,
                f"{label}: A-B left approaching at {approach:.4f}, none held; momentum drift {drift:.1e}")
    else:
        c.check(abs(approach) < 1e-12 and all(h == 1 for h in held) and drift < 1e-14
                and all(r["f_br[1]"] == 2 for r in rows),
                f"{label}: A-B approach {approach:.1e} (v_A {rows[-1]['v_u1']:.6f}, v_B {rows[-1]['v_u2']:.6f}, "
                f"v_C {rows[-1]['v_u3']:.6f}), held {held}; momentum drift {drift:.1e}")


# 10. A contact without a bridge: the same row, but A is dry (not in the fix's group, so
# no A-B bridge; ID 1, so the dry atom holds the pair). The bridge solve pushes B onto A;
# with contacts yes the pair ends at zero approach (output 10 = 1: one contact held) and A
# is pushed along, with contacts no the setup's solve leaves B approaching A and A still
# (the next step's collisions then stop the pair, after the drift moved it deeper). Momentum
# -1 either way; 1 rank and 2 (A and B on different ranks).
for flag, nprocs in (("yes", 1), ("yes", 2), ("no", 1)):
    rows = thermo(run_ok(contacts_deck(flag, nprocs, dry=True), workdir=workdir(), nprocs=nprocs)[0])
    approach = max(r["v_u1"] - r["v_u2"] for r in rows)
    drift = max(abs(r["c_p[1]"] + 1.0) for r in rows)
    held = [r["f_br[10]"] for r in rows]
    label = f"dry-wet contact, contacts {flag} on {nprocs} rank(s)"
    one_bridge = all(r["f_br[1]"] == 1 for r in rows)
    if flag == "no":
        # (at setup: from step 1 on the collisions see the pair approaching and stop it)
        first = rows[0]["v_u1"] - rows[0]["v_u2"]
        c.check(first > 0.05 and rows[0]["v_u1"] == 0.0 and all(h == 0 for h in held)
                and drift < 1e-14 and one_bridge,
                f"{label}: after the setup solve B approaches the dry A at {first:.4f}, A still; "
                f"momentum drift {drift:.1e}")
    else:
        c.check(abs(approach) < 1e-12 and rows[-1]["v_u1"] < -0.05 and all(h == 1 for h in held)
                and drift < 1e-14 and one_bridge,
                f"{label}: approach {approach:.1e} (v_A {rows[-1]['v_u1']:.6f}, v_B {rows[-1]['v_u2']:.6f}, "
                f"v_C {rows[-1]['v_u3']:.6f}), held {held}; momentum drift {drift:.1e}")


# 11. centripetal: two touching bridged discs (d = m = 1) turning rigidly about their centre
# at omega (orbit and spins), moved by fix nve/sphere. In continuous time the pair separates
# at omega^2 r tau, 2 pi omega tau per revolution to leading order in omega tau; with the
# geometry frozen over the step the straight-line drift adds r (omega dt)^2/2 per step,
# which the bridge cannot undo (1 + dt/(2 tau) times as much in all). The Table 2 regime:
# omega tau = 5e-4, dt/tau = 36 (349 steps a revolution). 'centripetal yes' makes the bridge
# resist the drift's separation change: within 10 % of the continuous-time value.
def rotating_pair(flag):
    tau, omega = 0.01, 0.05    # omega tau = 5e-4
    dt = 36 * tau
    steps = round(2 * math.pi / (omega * dt))
    deck = head(cutoff=3.0) + f"""region box block -10 10 -10 10 -0.5 0.5 units box
create_box 1 box
create_atoms 1 single -0.5 0 0 units box
create_atoms 1 single 0.5 0 0 units box
set group all diameter 1.0
set group all mass 1.0
group one id 1
group two id 2
velocity one set 0 {-0.5 * omega!r} 0
velocity two set 0 {0.5 * omega!r} 0
set group all omega 0 0 {omega!r}
{tail()}
fix br all binder/bridges law constant tau {tau} form 1e-9 centripetal {flag}
timestep {dt}
variable r equal sqrt((x[2]-x[1])^2+(y[2]-y[1])^2)
thermo_style custom step v_r f_br[1]
thermo_modify norm no format float %.17g
thermo {steps}
run {steps}
"""
    rows = thermo(run_ok(deck)[0])
    return (rows[-1]["v_r"] - 1.0) / (2 * math.pi * omega * tau), rows[-1]["f_br[1]"]


for flag, lo, hi in (("no", 0.9 * 19, 1.1 * 19), ("yes", 0.9, 1.1)):
    ratio, nb = rotating_pair(flag)
    c.check(lo < ratio < hi and nb == 1,
            f"rotating pair, centripetal {flag}: stretch of one revolution {ratio:.3f} x 2 pi omega tau r "
            f"(expected {lo:.2f}-{hi:.2f}), bridges {nb:g}")


# 12. speculative: wet disks A (x = -0.5) and B (x = 0.83, gap 0.33, no bridge: form 0.001)
# with B moving towards A at 1, dt = 0.1, e = 0 collisions. Without speculative contacts the
# fourth drift takes B 0.07 into A before the collision stops the pair; with them the third
# step's solve lets the pair close only its remaining gap of 0.03, so the drift brings it to
# touching, no further, and a bridge forms there. Either way the pair ends moving together
# at -0.5 (momentum -1). The processor boundary (x = 0) separates A from B on 2 ranks.
def closing_pair(flag, nprocs):
    deck = row_of_discs((-0.5, 0.83), nprocs) + f"""set atom 2 vx -1.0
{tail()}
fix br all binder/bridges law constant tau 0.05 form 0.001 tolerance 1e-13 speculative {flag}
timestep 0.1
variable gap equal sqrt((x[2]-x[1])^2+(y[2]-y[1])^2)-1.0
variable u1 equal vx[1]
variable u2 equal vx[2]
compute p all reduce sum vx
thermo_style custom step v_gap v_u1 v_u2 c_p f_br[1]
thermo_modify norm no format float %.17g
thermo 1
run 8
"""
    return thermo(run_ok(deck, workdir=workdir(), nprocs=nprocs)[0])


for flag, nprocs in (("no", 1), ("yes", 1), ("yes", 2)):
    rows = closing_pair(flag, nprocs)
    deepest = -min(r["v_gap"] for r in rows)
    end = rows[-1]
    drift = max(abs(r["c_p"] + 1.0) for r in rows)
    together = abs(end["v_u1"] + 0.5) < 1e-12 and abs(end["v_u2"] + 0.5) < 1e-12
    label = f"closing pair, speculative {flag} on {nprocs} rank(s)"
    if flag == "no":
        c.check(abs(deepest - 0.07) < 1e-9 and together and drift < 1e-14,
                f"{label}: B sinks {deepest:.4f} into A (0.07 expected) before the collision; ends at "
                f"{end['v_u1']:.6f}, {end['v_u2']:.6f}; momentum drift {drift:.1e}")
    else:
        c.check(deepest < 1e-12 and together and end["f_br[1]"] == 1 and drift < 1e-14,
                f"{label}: deepest overlap {deepest:.1e}, a bridge formed ({end['f_br[1]']:.0f}); ends at "
                f"{end['v_u1']:.6f}, {end['v_u2']:.6f}; momentum drift {drift:.1e}")


# 13. forces: two touching bridged discs (d = m = 1) pulled apart by fix addforce, -F on 1
# and +F on 2, dt/tau = 36. The relative velocity obeys dg/dt = 2F/m - 2 c g/m (c = m_red/tau):
# steady separation at F/c. With 'forces yes' the step's forces enter the solve, which is
# then backward Euler with the forces explicit: the drift separates the pair at exactly F/c.
# Without, the integrator adds dt f/m after the solve, undamped, and the drift separates it
# at F/c (1 + dt/tau) = 37 F/c. 1 and 2 ranks (the discs on different ranks).
def pulled_pair(flag, nprocs):
    tau, dt, F = 0.01, 0.36, 0.01
    deck = row_of_discs((-0.5, 0.5), nprocs) + f"""group one id 1
group two id 2
{tail()}
fix pull1 one addforce {-F!r} 0.0 0.0
fix pull2 two addforce {F!r} 0.0 0.0
fix br all binder/bridges law constant tau {tau!r} form 1e-9 tolerance 1e-13 forces {flag}
timestep {dt!r}
variable r equal x[2]-x[1]
compute p all reduce sum vx
thermo_style custom step v_r c_p f_br[1]
thermo_modify norm no format float %.17g
thermo 10
run 50
"""
    rows = thermo(run_ok(deck, workdir=workdir(), nprocs=nprocs)[0])
    rate = (rows[-1]["v_r"] - rows[-2]["v_r"]) / (10 * dt)
    return rate / (F / (0.5 / tau)), max(abs(r["c_p"]) for r in rows), rows[-1]["f_br[1]"]


for flag, nprocs, expected in (("no", 1, 37.0), ("yes", 1, 1.0), ("yes", 2, 1.0)):
    ratio, drift, nb = pulled_pair(flag, nprocs)
    c.check(abs(ratio - expected) < 1e-6 * expected and drift < 1e-14 and nb == 1,
            f"pulled pair, forces {flag} on {nprocs} rank(s): steady separation rate {ratio:.9f} x F/c "
            f"(expected {expected:g}); momentum drift {drift:.1e}")


# ---------------------------------------------------------------------------------------
# 14. Warnings of a solve that runs out of iterations: the restart test's cluster with
# 'iterations 1' (the CG cannot reach its tolerance in one). Each such step is counted in
# output 11, and at most 10 warnings are given since the fix was defined, over all its
# runs (one per run before: a deck of many short runs reached LAMMPS's own limit of 100
# warnings, after which LAMMPS prints none of any kind); the count goes on across a restart.
# ---------------------------------------------------------------------------------------
STARVED = f"""{tail()}
fix br all binder/bridges law constant tau 0.5 rupture 0.04 form 0.03 tolerance 1e-10 iterations 1
timestep 0.01
thermo_style custom step f_br[11] f_br[12]
thermo_modify norm no
thermo 1
"""
for np_ in (1, 2):
    out, wd = run_ok(head(cutoff=2.0) + f"read_data {data}\n" + STARVED + "run 4\n" * 4 +
                     "write_restart starved.restart\n", workdir=workdir(), nprocs=np_)
    warned = out.count("WARNING: Fix binder/bridges: bridge solve did not converge on step")
    rows = thermo(out)
    counted = rows[-1]["f_br[11]"] if rows else -1
    solved = len({int(r["Step"]) for r in rows})    # the setup solve of step 0 and steps 1-16
    more, _ = run_ok(f"{PREAMBLE}\nread_restart starved.restart\n" + STARVED + "run 4\n", workdir=wd, nprocs=np_)
    after = thermo(more)[-1]["f_br[11]"] if thermo(more) else -1
    c.check(warned == 10 and counted == solved == 17 and after == counted + 4 and
            "further such warnings, in this run and later ones, are only counted (the fix's output 11)" in out,
            f"iterations 1 in four runs of 4 steps, {np_} rank(s): {warned} warnings in all (expected 10), "
            f"{counted:.0f} unconverged steps counted of {solved} solved (expected 17), {after:.0f} after a "
            f"restart and 4 more steps (expected {counted + 4:.0f})")


c.finish()
