"""compute fragments: connected components of fix binder/bridges' network.

A constructed 2D configuration in a periodic box of 20 x 20: three clusters of touching
discs (bridged by the fix's initial bridges, form 1e-6) and two isolated discs, with IDs
shuffled so that bridges are held on either side of every boundary:
  A: 4 x 3 square lattice turned by 20 degrees, d = 1, across the periodic x boundary (and
     on 2 ranks the processor boundary there);
  B: 3 x 3 triangular patch, d = 0.9, across the periodic y boundary (consistent image
     flags) and the processor boundary;
  C: a chain of 5 discs of mixed diameters, one of them written with a wrong image flag
     (ix = -1 inside the box: its image-flag position is a box length off, which the
     compute must undo along the bridges);
  two singles.
The reference (computed here, independently of the compute's algorithm): bridges are the
pairs within form of contact (minimum image), components by union-find, masses summed in
ID order (so the mass ratio is compared exactly), contiguous positions by minimum image
from each fragment's smallest ID, farthest pair by brute force, gyration axis from the 2x2
tensor. Checked on 1 and 2 ranks (identical), per-atom fragment IDs (and stock chunk/atom
+ reduce/chunk on them), a subgroup (bridges to atoms outside it ignored), A and C alone,
mass0/d0, norm yes. A chain across the y boundary of a tilted box (xy = 3) with a wrong
image flag. Then A is pulled apart (its two halves kicked away from each other, rupture 0.05):
one more fragment, the mass ratio that of the heavier half. Ties last (bad input: test_bad_inputs.py)."""
import math
import os
import random
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import PREAMBLE, Checks, read_dump, run_ok, thermo  # noqa: E402

c = Checks()
L = 20.0                    # box -10 .. 10 in x and y
FORM, RUPTURE = 1e-6, 0.05
GAP = 1e-9                  # contacts are this far apart (within FORM)
A_ANGLE = 20.0              # cluster A: a square lattice turned by this angle
COLS = ["c_frag[%d]" % k for k in range(1, 8)]


def triangular(i_n, j_n, d, x0, y0):
    s = d + GAP
    return [((i, j), x0 + i * s + j * s / 2, y0 + j * s * math.sqrt(3) / 2) for j in range(j_n) for i in range(i_n)]


def square(i_n, j_n, d, x0, y0, angle):
    s, ca, sa = d + GAP, math.cos(math.radians(angle)), math.sin(math.radians(angle))
    return [((i, j), x0 + i * s * ca - j * s * sa, y0 + i * s * sa + j * s * ca) for j in range(j_n) for i in range(i_n)]


def build():
    """atoms: dicts with cluster name, diameter, density, unwrapped-contiguous x, y, and the
    position and image flags written to the data file"""
    rng = random.Random(31)
    atoms = []
    for (i, j), x, y in square(4, 3, 1.0, 8.6, 1.5, A_ANGLE):
        atoms.append(dict(cl="A", half=0 if i < 2 else 1, d=1.0, rho=rng.uniform(1.0, 1.2), x=x, y=y))
    for (i, j), x, y in triangular(3, 3, 0.9, -0.8, -10.6):
        atoms.append(dict(cl="B", half=j, d=0.9, rho=rng.uniform(0.8, 1.0), x=x, y=y))
    ds = [1.2, 0.8, 1.0, 1.1, 0.9]
    ang, x, y = math.radians(35.0), -7.0, 5.5
    for k, d in enumerate(ds):
        if k:
            step = (ds[k - 1] + d) / 2 + GAP
            x, y = x + step * math.cos(ang), y + step * math.sin(ang)
        atoms.append(dict(cl="C", half=k, d=d, rho=rng.uniform(0.8, 1.2), x=x, y=y))
    atoms.append(dict(cl="S1", half=0, d=1.0, rho=1.0, x=5.0, y=-5.0))
    atoms.append(dict(cl="S2", half=0, d=1.3, rho=0.9, x=-4.0, y=-4.0))
    ids = list(range(1, len(atoms) + 1))
    rng.shuffle(ids)
    for a, tag in zip(atoms, ids):
        a["id"] = tag
        wx, ix = a["x"], 0
        wy, iy = a["y"], 0
        if wx >= 10.0:
            wx, ix = wx - L, 1       # A: wrapped with consistent image flags
        if wy < -10.0:
            wy, iy = wy + L, -1      # B: wrapped with consistent image flags
        if a["cl"] == "C" and a["half"] == 2:
            ix = -1                  # C: one wrong image flag (on purpose)
        a.update(wx=wx, wy=wy, ix=ix, iy=iy)
    return atoms


def write_data(path, atoms, kick=0.0):
    lines = ["fragments test", "", f"{len(atoms)} atoms", "1 atom types", "",
             "-10 10 xlo xhi", "-10 10 ylo yhi", "-0.5 0.5 zlo zhi", "", "Atoms # sphere", ""]
    for a in sorted(atoms, key=lambda a: a["id"]):
        lines.append(f"{a['id']} 1 {a['d']!r} {a['rho']!r} {a['wx']!r} {a['wy']!r} 0.0 {a['ix']} {a['iy']} 0")
    lines += ["", "Velocities", ""]
    for a in sorted(atoms, key=lambda a: a["id"]):
        v = (kick if a["half"] == 1 else -kick) if a["cl"] == "A" else 0.0
        vx, vy = v * math.cos(math.radians(A_ANGLE)), v * math.sin(math.radians(A_ANGLE))
        lines.append(f"{a['id']} {vx!r} {vy!r} 0 0 0 0")
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")


def head():
    return f"""{PREAMBLE}
units lj
dimension 2
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes cutoff 2.0
processors * 1 1
"""


def deck(data, run, computes="compute frag all fragments br", extra="", norm_yes=False, extra_cols=""):
    cols = " ".join(COLS)
    again = "thermo_modify norm yes\nrun 0\n" if norm_yes else ""
    return head() + f"""read_data {data}
pair_style hard/overlap
pair_coeff * * 0.0
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
fix move all nve/sphere disc
fix 2d all enforce2d
fix br all binder/bridges law constant tau 0.05 form {FORM} rupture {RUPTURE}
{computes}
timestep 0.005
{extra}
thermo_style custom step {cols} f_br[1] f_br[2] f_br[3] {extra_cols}
thermo_modify norm no format float %.17g
thermo 10
dump d all custom {max(run, 1)} frag.dump id mass diameter x y ix iy c_frag
dump_modify d sort id format float %.17g
run {run}
{again}"""


# ------------------------------------------------------------------------------------------
# the reference
# ------------------------------------------------------------------------------------------
def min_image(d):
    return d - L * round(d / L)


def reference(atoms, members, bridged, d0=None, m0=None):
    """atoms: {id: dict(m, d, x, y)} with x, y unwrapped by image flags; members: IDs of the
    group; bridged(a, b): whether the pair is bridged. Returns the 7 values, the per-atom
    fragment IDs, d0, m0 and the fragment masses."""
    ids = sorted(members)
    parent = {i: i for i in ids}

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for ia, a in enumerate(ids):
        for b in ids[ia + 1:]:
            if bridged(a, b):
                ra, rb = find(a), find(b)
                if ra != rb:
                    parent[max(ra, rb)] = min(ra, rb)
    comps = {}
    for i in ids:                  # ascending: masses summed in ID order
        comps.setdefault(find(i), []).append(i)
    label = {i: min(comps[find(i)]) for i in ids}
    fmass = {}
    for i in ids:
        fmass[label[i]] = fmass.get(label[i], 0.0) + atoms[i]["m"]
    if m0 is None:
        m0 = 0.0
        for i in ids:
            m0 += atoms[i]["m"]

    def major(pts):
        best, pair = -1.0, None
        for x in range(len(pts)):
            for y in range(x + 1, len(pts)):
                dd = math.hypot(pts[x][0] - pts[y][0], pts[x][1] - pts[y][1])
                if dd > best:
                    best, pair = dd, (x, y)
        return best + 0.5 * (pts[pair[0]][2] + pts[pair[1]][2])

    if d0 is None:
        d0 = major([(atoms[i]["x"], atoms[i]["y"], atoms[i]["d"]) for i in ids])
    frags = sorted(r for r in fmass if len(comps[find(r)]) >= 2)
    singles = sum(1 for r in fmass if len(comps[find(r)]) == 1)
    best = None
    for r in frags:                # ascending: a tie keeps the smaller ID
        if best is None or fmass[r] > fmass[best]:
            best = r
    vals = [len(frags), 0.0, singles, 1.0, 0.0, 0.0, 0.0]
    if best is not None:
        root = atoms[best]
        pts = []
        for i in comps[find(best)]:
            dx = root["x"] + min_image(atoms[i]["x"] - root["x"])
            dy = root["y"] + min_image(atoms[i]["y"] - root["y"])
            pts.append((dx, dy, atoms[i]["d"]))
        n = len(pts)
        cx, cy = sum(p[0] for p in pts) / n, sum(p[1] for p in pts) / n
        sxx = sum((p[0] - cx) ** 2 for p in pts) / n
        syy = sum((p[1] - cy) ** 2 for p in pts) / n
        sxy = sum((p[0] - cx) * (p[1] - cy) for p in pts) / n
        orient = math.degrees(0.5 * math.atan2(2 * sxy, sxx - syy)) % 180.0
        ratio = fmass[best] / m0
        vals = [len(frags), ratio, singles, 1.0 if ratio < 0.9 else 0.0, n, major(pts) / d0, orient]
    return vals, label, d0, m0, fmass


def dumped(wd):
    cols, data = read_dump(os.path.join(wd, "frag.dump"))
    k = {name: cols.index(name) for name in cols}
    atoms = {i: dict(m=v[k["mass"]], d=v[k["diameter"]], x=v[k["x"]] + L * v[k["ix"]],
                     y=v[k["y"]] + L * v[k["iy"]], frag=v[k["c_frag"]]) for i, v in data.items()}
    return atoms


def contact(atoms, a, b, within):
    pa, pb = atoms[a], atoms[b]
    r = math.hypot(min_image(pa["x"] - pb["x"]), min_image(pa["y"] - pb["y"]))
    return r - 0.5 * (pa["d"] + pb["d"]) <= within


def compare(name, got, want):
    """exact for counts, the mass ratio and the flag; 1e-12 for E, 1e-9 degrees for the angle"""
    names = ["fragments", "m_a/m_a0", "singles", "broken", "atoms", "E", "orientation"]
    bad = []
    for k in range(7):
        if k in (5, 6):
            ok = abs(got[k] - want[k]) <= (1e-12 * abs(want[k]) if k == 5 else 1e-9)
        else:
            ok = got[k] == want[k]
        if not ok:
            bad.append(f"{names[k]} {got[k]!r} != {want[k]!r}")
    text = ", ".join(f"{names[k]} {got[k]:.12g}" for k in range(7))
    c.check(not bad, f"{name}: {text}" + (" -- " + "; ".join(bad) if bad else ""))


def row_values(row, prefix="c_frag"):
    return [row[f"{prefix}[{k}]"] for k in range(1, 8)]


def workdir():
    return tempfile.mkdtemp(prefix="wetagg-fragments-", dir=os.getcwd())


built = build()
by_cluster = {}
for a in built:
    by_cluster.setdefault(a["cl"], []).append(a["id"])

# ------------------------------------------------------------------------------------------
# 1. the constructed configuration, 1 and 2 ranks
# ------------------------------------------------------------------------------------------
wd0 = workdir()
data = os.path.join(wd0, "fragments.data")
write_data(data, built)
B_MIDDLE = sorted(a["id"] for a in built if a["cl"] == "B" and a["half"] == 1)
sub_ids = " ".join(str(i) for i in B_MIDDLE)
a_ids = " ".join(str(i) for i in sorted(by_cluster["A"]))
c_ids = " ".join(str(i) for i in sorted(by_cluster["C"]))
computes = f"""compute frag all fragments br
group nob id {sub_ids}
group sub subtract all nob
compute sub sub fragments br
compute given all fragments br mass0 10.0 d0 5.0
variable m atom mass
compute ch all chunk/atom c_frag compress yes
compute cm all reduce/chunk ch sum v_m
fix chunks all ave/time 1 1 1 c_cm mode vector file chunks.dat format " %.17g"
group agg id {a_ids}
compute agg agg fragments br
group chain id {c_ids}
compute chain chain fragments br d0 5.0"""
cols_extra = " ".join(f"c_{name}[{k}]" for name in ("sub", "given", "agg", "chain") for k in range(1, 8))
runs = {}
for np_ in (1, 2):
    d = deck(data, 0, computes=computes, norm_yes=(np_ == 1), extra_cols=cols_extra)
    out, wd = run_ok(d, nprocs=np_, workdir=workdir())
    runs[np_] = (out, wd, thermo(out))

out1, wd1, rows1 = runs[1]
atoms0 = dumped(wd1)
members = set(atoms0)
bridged0 = {(a, b) for a in members for b in members if a < b and contact(atoms0, a, b, FORM)}


def is_bridged0(a, b):
    return (min(a, b), max(a, b)) in bridged0


want, label, D0, M0, fmass = reference(atoms0, members, is_bridged0)
got = row_values(rows1[0])
nb = rows1[0]["f_br[1]"]
c.check(nb == len(bridged0) and len(bridged0) > 30,
        f"fix binder/bridges made {nb:.0f} initial bridges, as many as pairs within form of contact ({len(bridged0)})")
compare(f"1 rank, clusters of {len(by_cluster['A'])}/{len(by_cluster['B'])}/{len(by_cluster['C'])} + 2 singles "
        f"(m_a0 {M0:.6f}, d0 {D0:.6f})", got, want)
c.check(want[0] == 3 and want[2] == 2 and want[4] == 12 and want[3] == 1.0,
        f"reference: 3 fragments, 2 singles, largest (A) of 12, broken as the group holds all three clusters "
        f"(m_a/m_a0 {want[1]:.6f} < 0.9)")
logged = f"initial agglomerate mass m_a0 = {M0:.10g}"
c.check(logged in out1 and out1.count("Compute fragments frag:") == 1,
        f"m_a0 and d0 logged once at setup: '{logged}, major axis d0 = {D0:.8g}'")

# per atom: the fragment ID (smallest ID of its fragment; a single its own ID)
per_atom = all(atoms0[i]["frag"] == label[i] for i in members)
expect_ids = sorted({min(by_cluster[k]) for k in by_cluster})
c.check(per_atom and sorted({atoms0[i]["frag"] for i in members}) == expect_ids,
        f"per-atom fragment IDs: the smallest ID of each fragment ({expect_ids}), every atom right")
with open(os.path.join(wd1, "chunks.dat")) as fh:
    chunk_lines = [l.split() for l in fh if l.strip() and not l.startswith("#")]
blocks, k = [], 0
while k < len(chunk_lines):    # blocks of "step nrows", then nrows lines "row value"
    nrows = int(chunk_lines[k][1])
    blocks.append([float(r[1]) for r in chunk_lines[k + 1:k + 1 + nrows]])
    k += 1 + nrows
chunk_mass = blocks[0] if blocks else []
ref_chunk = [fmass[r] for r in sorted(fmass)]
c.check(len(chunk_mass) == 5 and all(abs(x - y) <= 1e-14 * y for x, y in zip(chunk_mass, ref_chunk)),
        f"stock compute chunk/atom c_frag + reduce/chunk: {len(chunk_mass)} chunks, masses "
        f"{', '.join(f'{x:.6f}' for x in chunk_mass)}")

# subgroup without B's middle row: B falls into two rows of 3 (bridges to atoms outside the
# group ignored), m_a0 and d0 of the subgroup
sub_members = members - set(B_MIDDLE)
want_sub = reference(atoms0, sub_members, is_bridged0)[0]
compare("subgroup without B's middle row", row_values(rows1[0], "c_sub"), want_sub)
c.check(want_sub[0] == 4 and want_sub[2] == 2, "reference for the subgroup: 4 fragments (B in two), 2 singles")
want_given = reference(atoms0, members, is_bridged0, d0=5.0, m0=10.0)[0]
compare("mass0 10, d0 5 given", row_values(rows1[0], "c_given"), want_given)
want_agg = reference(atoms0, set(by_cluster["A"]), is_bridged0)[0]
compare("group = cluster A alone (the agglomerate)", row_values(rows1[0], "c_agg"), want_agg)
c.check(want_agg[:5] == [1, 1.0, 0, 0.0, 12] and abs(want_agg[5] - 1.0) < 1e-15,
        "reference for A alone: one fragment, m_a/m_a0 = 1, not broken, E(0) = 1")
# C alone: one image flag wrong, so its image-flag positions span a box length; its E is
# that of the contiguous chain
want_chain = reference(atoms0, set(by_cluster["C"]), is_bridged0, d0=5.0)[0]
compare("group = chain C alone, d0 5", row_values(rows1[0], "c_chain"), want_chain)
split = [atoms0[i]["x"] for i in by_cluster["C"]]
c.check(max(split) - min(split) > 15 and 0.5 < want_chain[5] < 1.2,
        f"chain C's image-flag positions span {max(split) - min(split):.2f} in x; its major axis "
        f"{5.0 * row_values(rows1[0], 'c_chain')[5]:.9f} is that of the contiguous chain")
if len(rows1) > 1:
    n_atoms = len(members)
    normed = row_values(rows1[1])
    expect_norm = [got[k] / n_atoms if k in (0, 2, 4) else got[k] for k in range(7)]
    c.check(all(abs(x - y) <= 1e-15 * max(1.0, abs(y)) for x, y in zip(normed, expect_norm)),
            f"thermo_modify norm yes divides the counts (1, 3, 5) by the {n_atoms} atoms and nothing else")

rows2 = runs[2][2]
atoms0_2 = dumped(runs[2][1])
same = all(row_values(rows1[0], p) == row_values(rows2[0], p) for p in ("c_frag", "c_sub", "c_given", "c_agg", "c_chain"))
c.check(same and all(atoms0_2[i]["frag"] == atoms0[i]["frag"] for i in members),
        "2 ranks (A and B across the processor boundary): all five computes' vectors and the per-atom IDs "
        "identical to 1 rank, to the last bit")

# ------------------------------------------------------------------------------------------
# 1b. a sheared (tilted, Lees-Edwards-like) box, xy = 3: a chain across the y boundary,
# whose periodic image there is shifted by (xy, Ly). Written wrapped, the image flags of
# its upper end consistent except for one atom (iy = 0): the compute must put that atom
# back with the tilted box vector. E (d0 = 1: the major axis) and orientation against the
# chain as constructed; 1 and 2 ranks.
# ------------------------------------------------------------------------------------------
TILT = 3.0
chain_d = [1.0, 0.9, 1.2, 0.8, 1.1, 1.0]
ang, x, y = math.radians(62.0), 1.5, 6.6
chain = []
for k, dk in enumerate(chain_d):
    if k:
        step = (chain_d[k - 1] + dk) / 2 + GAP
        x, y = x + step * math.cos(ang), y + step * math.sin(ang)
    chain.append((x, y, dk))
lines = ["tilted", "", f"{len(chain)} atoms", "1 atom types", "", "-10 10 xlo xhi", "-10 10 ylo yhi",
         "-0.5 0.5 zlo zhi", f"{TILT} 0 0 xy xz yz", "", "Atoms # sphere", ""]
for k, (x, y, dk) in enumerate(chain):
    iy = 0
    if y >= 10.0:
        x, y, iy = x - TILT, y - L, 1
        if k == len(chain) - 1:
            iy = 0                   # wrong on purpose
    lines.append(f"{k + 1} 1 {dk!r} 1.0 {x!r} {y!r} 0.0 0 {iy} 0")
wdt = workdir()
with open(os.path.join(wdt, "tilted.data"), "w") as fh:
    fh.write("\n".join(lines) + "\n")


def major_and_orientation(pts):
    best = max((math.hypot(p[0] - q[0], p[1] - q[1]) + 0.5 * (p[2] + q[2]), a, b)
               for a, p in enumerate(pts) for b, q in enumerate(pts) if a < b)
    n = len(pts)
    cx, cy = sum(p[0] for p in pts) / n, sum(p[1] for p in pts) / n
    sxx = sum((p[0] - cx) ** 2 for p in pts) / n
    syy = sum((p[1] - cy) ** 2 for p in pts) / n
    sxy = sum((p[0] - cx) * (p[1] - cy) for p in pts) / n
    return best[0], math.degrees(0.5 * math.atan2(2 * sxy, sxx - syy)) % 180.0


tilted_major, tilted_orient = major_and_orientation(chain)
tilted = {}
for np_ in (1, 2):
    out, _ = run_ok(head() + f"""read_data tilted.data
pair_style hard/overlap
pair_coeff * * 0.0
neighbor 0.3 bin
fix move all nve/sphere disc
fix br all binder/bridges law constant tau 0.05 form {FORM}
compute frag all fragments br d0 1.0
compute shape all agglomerate d0 1.0
thermo_style custom step {" ".join(COLS)} c_shape[1]
thermo_modify norm no format float %.17g
run 0
""", nprocs=np_, workdir=wdt)
    tilted[np_] = thermo(out)[0]
t = tilted[1]
c.check(t["c_frag[1]"] == 1 and t["c_frag[5]"] == len(chain) and abs(t["c_frag[6]"] - tilted_major) < 1e-12
        and abs(t["c_frag[7]"] - tilted_orient) < 1e-9 and abs(t["c_shape[1]"] - tilted_major) > 1.0
        and row_values(tilted[2]) == row_values(t),
        f"tilted box (xy {TILT}), chain of {len(chain)} across the y boundary with one wrong image flag: major axis "
        f"{t['c_frag[6]']:.12f} (constructed {tilted_major:.12f}; compute agglomerate from the image flags "
        f"{t['c_shape[1]']:.6f}), orientation {t['c_frag[7]']:.9f} (constructed {tilted_orient:.9f}), 2 ranks identical")

# ------------------------------------------------------------------------------------------
# 2. rupture: A's halves (2 x 3 each) kicked apart at 0.5 each along its rows, tau 0.05,
# rupture 0.05: the 3 bridges across the cut rupture (by step 10) and no other
# ------------------------------------------------------------------------------------------
KICK, STEPS = 0.5, 200
wdr = workdir()
data_r = os.path.join(wdr, "pulled.data")
write_data(data_r, built, kick=KICK)
cross = {(a, b) for (a, b) in bridged0
         if {a, b} <= set(by_cluster["A"])
         and next(x["half"] for x in built if x["id"] == a) != next(x["half"] for x in built if x["id"] == b)}
pulled = {}
for np_ in (1, 2):
    out, wd = run_ok(deck(data_r, STEPS, extra="fix series all ave/time 10 1 10 c_frag[1] c_frag[2] file series.dat format \" %.17g\"\n"
                          "variable broken equal c_agg[4]",
                          computes=f"compute frag all fragments br\ngroup agg id {a_ids}\ncompute agg agg fragments br",
                          extra_cols=" ".join(f"c_agg[{k}]" for k in range(1, 8)) + " v_broken"),
                     nprocs=np_, workdir=workdir())
    pulled[np_] = (thermo(out), dumped(wd), wd)
rows, atoms_end, wdp = pulled[1]
first, last = rows[0], rows[-1]
# bridges at the end: the initial ones still within the rupture distance (no formations)
bridged_end = {p for p in bridged0 if contact(atoms_end, p[0], p[1], RUPTURE)}
want_end, label_end, _, _, _ = reference(
    atoms_end, members, lambda a, b: (min(a, b), max(a, b)) in bridged_end, d0=D0, m0=M0)
compare(f"after {STEPS} steps of pulling A apart", row_values(last), want_end)
c.check(last["c_frag[1]"] == first["c_frag[1]"] + 1 and last["f_br[2]"] == len(cross) and last["f_br[3]"] == 0
        and bridged0 - bridged_end == cross and all(atoms_end[i]["frag"] == label_end[i] for i in members),
        f"rupture: fragments {first['c_frag[1]']:.0f} -> {last['c_frag[1]']:.0f}, the {len(cross)} bridges "
        f"across the cut ruptured and no other ({last['f_br[2]']:.0f} ruptures, {last['f_br[3]']:.0f} formations); "
        f"per-atom IDs of the two halves right")
halves = [sum(atoms_end[i]["m"] for i in sorted(by_cluster["A"]) if next(x["half"] for x in built if x["id"] == i) == h)
          for h in (0, 1)]
c.check(last["c_frag[2]"] < first["c_frag[2]"] and abs(last["c_frag[2]"] - max(halves) / M0) < 1e-15
        and last["c_frag[5]"] == 6,
        f"mass ratio {first['c_frag[2]']:.9f} -> {last['c_frag[2]']:.9f} = heavier half {max(halves):.9f} / m_a0 "
        f"(halves {halves[0]:.6f}, {halves[1]:.6f}), 6 atoms")
# reference() takes d0 and m0 from the positions it is given: those of step 0 here
want_agg_end = reference(atoms_end, set(by_cluster["A"]), lambda a, b: (min(a, b), max(a, b)) in bridged_end,
                         d0=reference(atoms0, set(by_cluster["A"]), is_bridged0)[2],
                         m0=reference(atoms0, set(by_cluster["A"]), is_bridged0)[3])[0]
compare("group = A alone, pulled apart", row_values(last, "c_agg"), want_agg_end)
c.check(first["c_agg[4]"] == 0.0 and last["c_agg[4]"] == 1.0 and first["c_agg[1]"] == 1 and last["c_agg[1]"] == 2,
        f"A alone: 1 -> 2 fragments, m_a/m_a0 {first['c_agg[2]']:.6f} -> {last['c_agg[2]']:.6f}, broken 0 -> 1")
broke = [int(r["Step"]) for r in rows if r["c_frag[1]"] == 4]
c.check(bool(broke) and all(r["c_frag[1]"] == (4 if r["Step"] >= broke[0] else 3) for r in rows),
        f"the count goes from 3 to 4 once (by step {broke[0] if broke else None}) and stays")
same = all(row_values(a) == row_values(b) for a, b in zip(rows, pulled[2][0])) and len(rows) == len(pulled[2][0])
d = max(abs(atoms_end[i][k] - pulled[2][1][i][k]) for i in members for k in ("x", "y"))
c.check(same and all(pulled[2][1][i]["frag"] == atoms_end[i]["frag"] for i in members),
        f"pulled apart on 2 ranks: every thermo row of the compute identical to 1 rank (positions differ by {d:.1e})")
with open(os.path.join(wdp, "series.dat")) as fh:
    series = [l.split() for l in fh if l.strip() and not l.startswith("#")]
c.check(float(series[-1][1]) == last["c_frag[1]"] and float(series[-1][2]) == last["c_frag[2]"]
        and all(r["v_broken"] == r["c_agg[4]"] for r in rows),
        f"fix ave/time on c_frag[1], c_frag[2]: last line {series[-1][1]} {series[-1][2]}; an equal-style "
        f"variable of c_agg[4] follows it")

# ------------------------------------------------------------------------------------------
# 3. ties: two bridged pairs of equal mass, the one with the smaller ID is the largest
# ------------------------------------------------------------------------------------------
def tie_deck(first_angle, second_angle):
    lines = []
    for k, (ang, cx, cy) in enumerate(((first_angle, -5.0, 0.0), (second_angle, 5.0, 0.0))):
        ux, uy = math.cos(math.radians(ang)) * 0.5, math.sin(math.radians(ang)) * 0.5
        lines.append(f"create_atoms 1 single {cx - ux!r} {cy - uy!r} 0 units box")
        lines.append(f"create_atoms 1 single {cx + ux!r} {cy + uy!r} 0 units box")
    return head() + f"""region box block -10 10 -10 10 -0.5 0.5 units box
create_box 1 box
{chr(10).join(lines)}
set group all diameter 1.0
set group all mass 1.0
pair_style hard/overlap
pair_coeff * * 0.0
neighbor 0.3 bin
fix move all nve/sphere disc
fix br all binder/bridges law constant tau 0.05 form 1e-6
compute frag all fragments br
thermo_style custom step {' '.join(COLS)}
thermo_modify norm no format float %.17g
run 0
"""


for a1, a2 in ((30.0, 120.0), (120.0, 30.0)):
    r = thermo(run_ok(tie_deck(a1, a2), workdir=workdir())[0])[0]
    c.check(r["c_frag[1]"] == 2 and r["c_frag[2]"] == 0.5 and r["c_frag[5]"] == 2
            and abs(r["c_frag[7]"] - a1) < 1e-9 and r["c_frag[4]"] == 1,
            f"tie (pairs at {a1:.0f} and {a2:.0f} degrees, IDs 1-2 and 3-4): largest is the one with ID 1, "
            f"orientation {r['c_frag[7]']:.9f}, m_a/m_a0 0.5, broken")

# bad input: tests/deck/test_bad_inputs.py
c.finish()
