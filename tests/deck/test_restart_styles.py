"""Exact restarts of every WETAGG style, on 1 and 2 ranks.

Three decks use every style between them:
  gas      pair hard/overlap, fix hard/overlap/stats (set point on), fix neighbor/shear,
           under fix deform (Lees-Edwards, with a box flip in the second half), compute pair
  agg      an agglomerate: fix binder/stokes, fix recenter/shear, compute agglomerate,
           pair hard/overlap (e = 0.5) under fix deform
  bridges  fix binder/bridges (rupture and formation on) with spins, compute fragments
For each deck and rank count:
  FULL   2N steps in one run, with 'restart N' writing a file in the middle of the run;
  SPLIT  N steps, write_restart, N more steps in the same process;
  B      a fresh lmp: plugin load, read_restart of SPLIT's file, the same style commands, N;
  C      a fresh lmp from FULL's mid-run file, N steps.
Compared: x, y, vx, vy (and omegaz with spins) of every atom from sorted dumps written with
%20.15g, and every global output of the styles (f_ID[...], c_ID[...]) at every thermo row
from step N on, written with %20.15g (enough digits to tell neighbouring doubles apart up
to the last one or two bits).

Tolerances (measured values in the PASS lines):
  bridges  zero: bit-identical at %20.15g on 1 and 2 ranks, every path (with
           'atom_modify sort 0 0.0', as LAMMPS's spatial sort at each run's setup reorders
           the atoms and the group's rigid-body sums then change in the last bit).
  agg, gas not bit-identical across a split (a run that ends and a new one, in the same
           process or after a restart): every run starts with a neighbor build and an
           atom sort, and the pair style adds each atom's impulses, and the rigid-frame
           sums add the atoms, in list order, so the first step after the split differs
           from the uninterrupted one by round-off (1e-16 relative), which the gas's chaos
           grows: measured about 3e-14 (agg, 64 + 64 steps) and 5e-13 to 1e-12 (gas,
           32 + 32 steps). Tolerances: agg 1e-12 absolute on positions and velocities,
           1e-10 relative on the outputs; gas 1e-10 and 1e-8. The gas is kept to 32 + 32
           steps: at 64 + 64 on 2 ranks the round-off once decided a discrete event (a
           grazing pair detected or not) and the trajectories parted by O(1). In these
           decks the solver's counts of a single step (compute pair (1)-(4)) and the
           collisional stress of a step are therefore not compared, the accumulated
           values are.
  What the plugin does for exactness: the pair style does not solve again at the setup of
  a run that starts at the step of its last solve (it did: a split run then parted from
  the uninterrupted one by the pairs the solver tolerance leaves approaching, about 1e-7 of
  the velocities), neither does fix recenter/shear recentre again; the per-rank sums
  (binder/stokes' dissipated energy, hard/overlap/stats' sums) are restored per rank; the
  fix deform numbers are dyadic (dt = 1/128, box lengths and rates exact in binary): fix
  deform interpolates the tilt between the run's first and last step, so otherwise a split
  run's tilt differs in the last bit.

Documented, by-design differences (checked as such):
  - compute pair hard/overlap (1)-(4) and the pressure at the first row of a split run are
    those of the (empty) setup pass, not of step N (values of one step, not accumulated);
  - fix hard/overlap/stats accumulates over the current run: after write_restart (between
    runs) the next run starts from zero, as in the same process, so B matches SPLIT; a
    file written during a run (C) continues the run's sums and matches FULL;
  - fix neighbor/shear: every run starts with a neighbor build, so the rebuilds it asks for
    after a split differ from the uninterrupted run's; its counters continue (B = SPLIT).
Teeth: a restart with one atom displaced by 1e-10 must differ; a restart whose fixes get
new IDs (their restart data is then not used) must differ in the accumulated outputs.
Also: write_data with the plugin's styles (pair ij, read back), and a restart file read by
lmp without the plugin loaded must stop with one clear ERROR.
"""
import os
import random
import re
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import PREAMBLE, Checks, read_dump, run_lmp, run_ok, thermo, turning_cluster  # noqa: E402

c = Checks()
FMT = "%20.15g"


def workdir(tag):
    return tempfile.mkdtemp(prefix=f"wetagg-rs-{tag}-", dir=os.getcwd())


# ---------------------------------------------------------------------------------------
# the decks: 'build' makes the system (not repeated after read_restart), 'styles' is what
# a user gives again after read_restart, 'cols' the accumulated/global outputs compared
# ---------------------------------------------------------------------------------------
HEAD = """units lj
dimension 2
atom_style sphere
atom_modify map array{sort}
boundary p p p
comm_modify vel yes{cut}
"""

GAS = dict(
    N=32, thermo=8, tol=1e-10, kick=1e-8,
    build=HEAD.format(cut="", sort="") + """region box prism 0 25 0 25 -0.5 0.5 0 0 0 units box
create_box 1 box
lattice sq 0.64 origin 0.5 0.5 0.0
create_atoms 1 box
set type 1 diameter 1.0
set type 1 mass 1.0
velocity all create 1.0 8273 dist gaussian mom yes
velocity all ramp vx 0.0 37.5 y 0.0 25 sum yes units box
pair_style hard/overlap
pair_coeff * * 0.9
timestep 0.0078125
""",
    styles="""pair_style hard/overlap
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
fix shear all deform 1 xy erate 1.5 remap v flip yes
fix move all nve
fix 2d all enforce2d
fix stats all hard/overlap/stats target 0.02
fix nb all neighbor/shear
compute coll all pair hard/overlap
variable tilt equal xy
compute pv all pressure NULL virial
""",
    cols=[f"c_coll[{k}]" for k in range(1, 6)] + [f"f_stats[{k}]" for k in range(1, 7)] +
         [f"f_nb[{k}]" for k in range(1, 5)] + ["v_tilt", "c_pv[4]"],
    dump="id x y vx vy",    # compared by minimum image: atoms are wrapped only at builds
    # values of one step that a split run's first row gives for its setup pass
    setup_row=[f"c_coll[{k}]" for k in range(1, 5)] + ["c_pv[4]"],
    per_run=[f"f_stats[{k}]" for k in range(1, 7)] + ["f_nb[1]", "f_nb[2]", "f_nb[3]", "f_nb[4]"],
    accumulated=["c_coll[5]", "f_stats[1]", "f_nb[1]"],
    fix_ids=["stats", "nb"],
)

AGG = dict(
    N=64, thermo=16, tol=1e-12, kick=1e-9,
    build=HEAD.format(cut="", sort="") + turning_cluster(),
    styles="""pair_style hard/overlap tolerance 1e-10 sweeps 1000
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
fix shear all deform 1 xy erate 0.5 remap v flip yes
fix drag all binder/stokes tau 0.02
fix 2d all enforce2d
fix centre all recenter/shear
compute shape all agglomerate d0 9.0
compute coll all pair hard/overlap
variable tilt equal xy
""",
    cols=["f_drag"] + [f"f_drag[{k}]" for k in range(1, 6)] + [f"f_centre[{k}]" for k in range(1, 7)] +
         [f"c_shape[{k}]" for k in range(1, 13)] + ["c_coll[5]", "v_tilt"],
    dump="id x y vx vy",
    setup_row=[],
    per_run=[],
    accumulated=["f_drag", "f_drag[2]", "f_centre[1]", "f_centre[2]"],
    fix_ids=["drag", "centre"],
)


def cluster_data(path):
    """A bridged 2D cluster that collides and spins, plus a pair kicked apart (ruptures in
    the second half) and one that closes (forms a bridge in the second half)."""
    rng = random.Random(99)
    atoms, tag = [], 0
    for j in range(5):
        for i in range(5):
            tag += 1
            atoms.append([tag, rng.uniform(0.96, 1.0), rng.uniform(0.8, 1.2), (i - 2) * 1.0, (j - 2) * 1.0, 0.0,
                          rng.gauss(0, 0.3), rng.gauss(0, 0.3), 0.0, 0.0, 0.0, rng.gauss(0, 0.3)])
    ids = list(range(1, tag + 1))
    rng.shuffle(ids)    # bridges across the rank boundary are held on both sides
    for k, a in enumerate(atoms):
        a[0] = ids[k]
    atoms += [[26, 1.0, 1.0, 5.0, 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
              [27, 1.0, 1.0, 6.0, 5.0, 0.0, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0],
              [28, 1.0, 1.0, -6.0, -5.0, 0.0, 0.25, 0.0, 0.0, 0.0, 0.0, 0.0],
              [29, 1.0, 1.0, -4.5175, -5.0, 0.0, -0.25, 0.0, 0.0, 0.0, 0.0, 0.0]]
    lines = ["bridged cluster", "", f"{len(atoms)} atoms", "1 atom types", "",
             "-10 10 xlo xhi", "-10 10 ylo yhi", "-0.5 0.5 zlo zhi", "", "Atoms # sphere", ""]
    lines += [f"{a[0]} 1 {a[1]!r} {a[2]!r} {a[3]!r} {a[4]!r} {a[5]!r}" for a in atoms]
    lines += ["", "Velocities", ""]
    lines += [f"{a[0]} " + " ".join(repr(v) for v in a[6:12]) for a in atoms]
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")


BRIDGES = dict(
    N=60, thermo=15, tol=0.0, kick=1e-10,
    build=HEAD.format(cut=" cutoff 2.0", sort=" sort 0 0.0") + """read_data ${data}
pair_style hard/overlap tolerance 1e-12 sweeps 1000
pair_coeff * * 0.0
timestep 0.01
""",
    styles="""pair_style hard/overlap tolerance 1e-12 sweeps 1000
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
fix move all nve/sphere disc
fix 2d all enforce2d
fix br all binder/bridges law constant tau 0.5 rupture 0.04 form 0.03 tolerance 1e-10
compute frag all fragments br mass0 26.0 d0 5.0
compute coll all pair hard/overlap
""",
    cols=[f"f_br[{k}]" for k in range(1, 9)] + [f"c_frag[{k}]" for k in range(1, 8)] + ["c_coll[5]"],
    dump="id x y vx vy omegaz",
    setup_row=[],
    per_run=[],
    accumulated=["f_br[2]", "f_br[3]", "f_br[4]", "f_br[7]"],
    fix_ids=["br"],
)


def output(deck):
    return (f"thermo_style custom step {' '.join(deck['cols'])}\n"
            f"thermo_modify norm no format float {FMT}\nthermo {deck['thermo']}\n")


def dump_cmd(deck, steps):
    return (f"dump d all custom {steps} final.dump {deck['dump']}\n"
            f"dump_modify d sort id format float {FMT}\n")


def rows_from(out, first):
    # WARNING lines (e.g. unconverged solves) may fall between thermo rows
    out = "\n".join(l for l in out.splitlines() if not l.startswith("WARNING"))
    return {int(r["Step"]): r for r in thermo(out) if r["Step"] >= first}


def row_diff(ref, got, cols, skip_first=()):
    """Largest difference over common rows and columns; skip_first: columns not compared
    at the first (setup) row of 'got'."""
    first = min(got)
    worst, where = 0.0, ""
    common = sorted(set(ref) & set(got))
    for s in common:
        for k in cols:
            if s == first and k in skip_first:
                continue
            d = abs(ref[s][k] - got[s][k])
            if k != "c_coll[5]":
                d /= max(1.0, abs(ref[s][k]))    # relative (absolute below 1)
            elif d <= COUNT_SLACK:
                d = 0.0
            if d > worst:
                worst, where = d, f"{k} at step {s}"
    return worst, where, len(common)


COUNT_SLACK = 0    # set per deck: unconverged steps may differ by one where round-off differs


def dump_diff(a, b, box=None):
    """Largest difference of the dumped values; with box = (Lx, Ly, xy) positions (the first
    two columns) by minimum image: each run wraps atoms at its own neighbor builds."""
    worst = 0.0
    for i in a:
        d = [x - y for x, y in zip(a[i], b[i])]
        if box:
            lx, ly, xy = box
            ny = round(d[1] / ly)
            d[1] -= ny * ly
            d[0] -= ny * xy
            d[0] -= round(d[0] / lx) * lx
        worst = max(worst, max(abs(x) for x in d))
    return worst


def dump_box(path):
    with open(path) as fh:
        lines = fh.read().splitlines()
    k = max(i for i, l in enumerate(lines) if l.startswith("ITEM: BOX BOUNDS"))
    xb = [float(w) for w in lines[k + 1].split()]
    yb = [float(w) for w in lines[k + 2].split()]
    xy = xb[2] if len(xb) > 2 else 0.0
    return (xb[1] - max(0.0, xy)) - (xb[0] - min(0.0, xy)), yb[1] - yb[0], xy


def restart_deck(deck, file, fixes_renamed=False, perturb=False):
    styles = deck["styles"]
    cols = deck["cols"]
    if fixes_renamed:
        for fid in deck["fix_ids"]:
            styles = re.sub(rf"^fix {fid} ", f"fix {fid}2 ", styles, flags=re.M)
            styles = styles.replace(f" fragments {fid} ", f" fragments {fid}2 ")
            cols = [re.sub(rf"^f_{fid}(\[|$)", rf"f_{fid}2\1", k) for k in cols]
    text = f"{PREAMBLE}read_restart {file}\n{styles}"
    if perturb:
        # (displace_atoms refuses to run before the fixes took up their per-atom restart data)
        text += f"group one id 1\nvariable vp atom vx+{deck['kick']}\nvelocity one set v_vp NULL NULL\n"
    d2 = dict(deck, cols=cols)
    return text + output(d2) + dump_cmd(deck, deck["N"]) + f"run {deck['N']}\n", cols


def lmp(text, wd, np_, data=None):
    variables = {"data": data} if data else None
    out, _ = run_ok(text, workdir=wd, nprocs=np_, variables=variables)
    return out


def check_deck(name, deck, np_, data=None):
    global COUNT_SLACK
    COUNT_SLACK = 1 if deck["tol"] > 0 else 0
    tol, otol = deck["tol"], 100 * deck["tol"]    # atoms (absolute), outputs (relative)
    N = deck["N"]
    wfull, wsplit = workdir(name), workdir(name)
    setup = PREAMBLE + deck["build"] + deck["styles"] + output(deck)
    out_full = lmp(setup + dump_cmd(deck, 2 * N) + f"restart {N} mid.*.restart\nrun {2 * N}\n", wfull, np_, data)
    out_split = lmp(setup + f"run {N}\nwrite_restart half.restart\n" + dump_cmd(deck, N) + f"run {N}\n",
                    wsplit, np_, data)
    full, split = (read_dump(os.path.join(w, "final.dump"))[1] for w in (wfull, wsplit))
    box = dump_box(os.path.join(wfull, "final.dump"))

    def dump_diff(a, b):
        return globals()["dump_diff"](a, b, box)
    r_full, r_split = rows_from(out_full, N), rows_from(out_split, N)

    wb, wc = workdir(name), workdir(name)
    text_b, _ = restart_deck(deck, os.path.join(wsplit, "half.restart"))
    text_c, _ = restart_deck(deck, os.path.join(wfull, f"mid.{N}.restart"))
    out_b, out_c = lmp(text_b, wb, np_), lmp(text_c, wc, np_)
    dump_b, dump_c = (read_dump(os.path.join(w, "final.dump"))[1] for w in (wb, wc))
    r_b, r_c = rows_from(out_b, N), rows_from(out_c, N)
    tag = f"{name}, {np_} rank(s)"
    # where round-off differs, the solver's counts of one step (collisions, fresh ones, their
    # overlap sum, sweeps) can differ by discrete events (a pair touching or not by 1e-13,
    # one sweep more) while the trajectories agree: not compared then
    discrete = [f"c_coll[{k}]" for k in range(1, 5)] + ["c_pv[4]"] if tol > 0 else []
    phys = [k for k in deck["cols"] if k not in deck["per_run"] and k not in discrete]
    every = [k for k in deck["cols"] if k not in discrete]

    # the split run in one process is the uninterrupted one
    d = dump_diff(full, split)
    t, where, n = row_diff(r_full, r_split, phys, deck["setup_row"])
    c.check(d <= tol and t <= otol and n >= 4,
            f"{tag}: run {N} + run {N} in one process vs run {2 * N}: atoms max difference {d:.1e} (tolerance "
            f"{tol}), {len(phys)} outputs on {n} rows max relative difference {t:.1e} {where} (tolerance {otol})")
    # B: fresh process from write_restart = the split run, every output; = FULL for the physics
    d = dump_diff(split, dump_b)
    t, where, n = row_diff(r_split, r_b, every)
    c.check(d <= tol and t <= otol and n >= 4,
            f"{tag}: write_restart + read_restart vs the same split in one process: atoms {d:.1e}, "
            f"{len(every)} outputs on {n} rows {t:.1e} {where}")
    d = dump_diff(full, dump_b)
    t, where, n = row_diff(r_full, r_b, phys, deck["setup_row"])
    c.check(d <= tol and t <= otol,
            f"{tag}: write_restart + read_restart vs run {2 * N}: atoms {d:.1e}, {len(phys)} outputs {t:.1e} {where}")
    # C: fresh process from the mid-run file = FULL, the per-run statistics included
    d = dump_diff(full, dump_c)
    cols_c = [k for k in every if not k.startswith("f_nb[")]
    t, where, n = row_diff(r_full, r_c, cols_c, deck["setup_row"])
    c.check(d <= tol and t <= otol and n >= 4,
            f"{tag}: mid-run restart file + read_restart vs run {2 * N}: atoms {d:.1e}, "
            f"{len(cols_c)} outputs {t:.1e} {where}")
    if "f_nb[1]" in deck["cols"]:
        # the counters go on from the restart: at the restart row they equal the full run's
        c.check(r_c[N]["f_nb[1]"] == r_full[N]["f_nb[1]"] > 0,
                f"{tag}: neighbor/shear rebuild count restored ({r_c[N]['f_nb[1]']:.0f}); after the restart's own "
                f"build {r_c[2 * N]['f_nb[1]']:.0f} against {r_full[2 * N]['f_nb[1]']:.0f} uninterrupted (by design)")
    if "f_stats[1]" in deck["cols"]:
        c.check(r_c[2 * N]["f_stats[1]"] == 2 * N and r_b[2 * N]["f_stats[1]"] == N,
                f"{tag}: hard/overlap/stats steps {r_c[2 * N]['f_stats[1]']:.0f} from the mid-run file (the run goes "
                f"on), {r_b[2 * N]['f_stats[1]']:.0f} after write_restart (a new run); mean overlap "
                f"{r_c[2 * N]['f_stats[4]']:.6g}, suggested dt {r_c[2 * N]['f_stats[6]']:.9g}")

    # teeth: a displaced atom, and fixes that do not pick up their restart data
    wt = workdir(name)
    text, _ = restart_deck(deck, os.path.join(wfull, f"mid.{N}.restart"), perturb=True)
    lmp(text, wt, np_)
    d = dump_diff(full, read_dump(os.path.join(wt, "final.dump"))[1])
    c.check(d > 10 * deck['tol'] and d > 1e-12, f"{tag}: teeth: one atom's vx changed by {deck['kick']} after read_restart: atoms differ by {d:.1e} (tolerance {deck['tol']})")
    wr = workdir(name)
    text, cols_r = restart_deck(deck, os.path.join(wfull, f"mid.{N}.restart"), fixes_renamed=True)
    r_r = rows_from(lmp(text, wr, np_), N)
    renamed = dict(zip(deck["cols"], cols_r))
    lost = [k for k in deck["accumulated"] if renamed[k] != k and r_r[2 * N][renamed[k]] != r_full[2 * N][k]]
    expect = [k for k in deck["accumulated"] if renamed[k] != k]
    c.check(lost == expect and expect,
            f"{tag}: teeth: fixes under new IDs (restart data unused) change {', '.join(lost)} "
            f"(e.g. {expect[0]} {r_r[2 * N][renamed[expect[0]]]:.10g} against {r_full[2 * N][expect[0]]:.10g})")
    return out_full, wfull


# ---------------------------------------------------------------------------------------
# the overlap set point across a restart: the time step that the controller applies
# between runs comes back from the restart file and the next correction is the same
# ---------------------------------------------------------------------------------------
def check_controller(np_):
    N = GAS["N"]
    correct = "timestep $(f_stats[6])\n"
    report = f'print "WETAGG controller dt $(dt:{FMT}) steps $(f_stats[1]) mean $(f_stats[4]:{FMT})"\n'
    setup = PREAMBLE + GAS["build"] + GAS["styles"] + output(GAS)
    first = f"run {N}\n{correct}run {N}\n{correct}"
    last = dump_cmd(GAS, N) + f"run {N}\n{report}{correct}{report}"
    w1, w2 = workdir("ctl"), workdir("ctl")
    out_a = lmp(setup + first + last, w1, np_)
    lmp(setup + first + "write_restart ctl.restart\n", w2, np_)
    out_b = lmp(f"{PREAMBLE}read_restart ctl.restart\n{GAS['styles']}{output(GAS)}{last}", w2, np_)
    pat = re.compile(r"^WETAGG controller dt\s+(\S+) steps\s+(\S+) mean\s+(\S+)", re.M)
    a, b = pat.findall(out_a), pat.findall(out_b)
    d = dump_diff(*(read_dump(os.path.join(w, "final.dump"))[1] for w in (w1, w2)))
    same = len(a) == 2 and len(b) == 2 and all(abs(float(x) - float(y)) <= 1e-8 * abs(float(x))
                                                for p, q in zip(a, b) for x, y in zip(p, q))
    c.check(same and d <= GAS["tol"] and a[0][0] != a[1][0],
            f"gas, {np_} rank(s): set point loop (dt corrected after each run of {N}), restart after the second "
            f"run: third run's dt {a[0][0] if a else '?'}, mean overlap {a[0][2] if a else '?'}, next dt "
            f"{a[1][0] if len(a) > 1 else '?'}, the same both ways; atoms {d:.1e}")


for np_ in (1, 2):
    check_deck("gas", GAS, np_)
    check_controller(np_)
    check_deck("agg", AGG, np_)
    data = os.path.join(workdir("data"), "cluster.data")
    cluster_data(data)
    out_br, wbr = check_deck("bridges", BRIDGES, np_, data=data)
    if np_ == 1:
        rows = rows_from(out_br, 0)
        n = BRIDGES["N"]
        c.check(rows[n]["f_br[2]"] < rows[2 * n]["f_br[2]"] and rows[n]["f_br[3]"] < rows[2 * n]["f_br[3]"],
                f"bridges: ruptures {rows[n]['f_br[2]']:.0f} -> {rows[2 * n]['f_br[2]']:.0f} and formations "
                f"{rows[n]['f_br[3]']:.0f} -> {rows[2 * n]['f_br[3]']:.0f} after the restart point")

# ---------------------------------------------------------------------------------------
# write_data / read_data: the restitution coefficients (all of them with 'pair ij', the
# cross ones have no mixing rule); the bridges are not data-file content (per-atom state
# of a fix, no MOLECULE topology): after read_data the fix makes its bridges anew
# ---------------------------------------------------------------------------------------
wd = workdir("data")
two = PREAMBLE + GAS["build"].replace("create_box 1 box", "create_box 2 box").replace(
    "pair_coeff * * 0.9", "group odd id 1:400:3\nset group odd type 2\npair_coeff 1 1 0.9\npair_coeff 2 2 0.3\n"
    "pair_coeff 1 2 0.6") + GAS["styles"] + "run 10\nwrite_data gas.data pair ij\nwrite_data gas_ii.data\n"
lmp(two, wd, 1)
with open(os.path.join(wd, "gas.data")) as fh:
    text = fh.read()
m = re.search(r"PairIJ Coeffs # hard/overlap\n\n((?:.+\n)+)", text)
c.check(m is not None and m.group(1).split("\n")[:3] == ["1 1 0.90000000000000002", "1 2 0.59999999999999998",
                                                         "2 2 0.29999999999999999"],
        f"write_data pair ij: PairIJ Coeffs {m.group(1).splitlines() if m else 'missing'}")
with open(os.path.join(wd, "gas_ii.data")) as fh:
    ii = "Pair Coeffs # hard/overlap" in fh.read()
out = lmp(PREAMBLE + HEAD.format(cut="", sort="") + "pair_style hard/overlap\nread_data gas.data\n" +
          GAS["styles"].replace("pair_style hard/overlap\n", "") + "run 10\n", wd, 1)
c.check(ii and "Loop time" in out, "write_data (Pair Coeffs) and read_data of 'pair ij' data run without any pair_coeff")

wdb = workdir("data")
data = os.path.join(wdb, "cluster.data")
cluster_data(data)
out = lmp(PREAMBLE + BRIDGES["build"] + BRIDGES["styles"] + output(BRIDGES) +
          "run 10\nwrite_data br.data\n", wdb, 2, data=data)
out2 = lmp(PREAMBLE + HEAD.format(cut=" cutoff 2.0", sort=" sort 0 0.0") + "pair_style hard/overlap tolerance 1e-12 sweeps 1000\n"
           "read_data br.data\n" + BRIDGES["styles"] + output(BRIDGES) + "run 10\n", wdb, 2)
c.check("Loop time" in out2 and thermo(out2)[0]["f_br[1]"] > 0,
        f"write_data with fix binder/bridges on 2 ranks does not crash; read_data back makes "
        f"{thermo(out2)[0]['f_br[1]']:.0f} bridges anew (had {thermo(out)[-1]['f_br[1]']:.0f}: bridges are not in data files)")

# ---------------------------------------------------------------------------------------
# a restart file with the plugin's styles read by lmp without 'plugin load'
# ---------------------------------------------------------------------------------------
for np_ in (1, 2):
    if np_ == 1:
        lmp(PREAMBLE + GAS["build"] + GAS["styles"] + "run 2\nwrite_restart gas.restart\n", wd, 1)
    rc, out, _ = run_lmp(f"read_restart {os.path.join(wd, 'gas.restart')}\nrun 1\n", workdir=workdir("noplugin"),
                         nprocs=np_, timeout=120)
    errors = [l for l in out.splitlines() if l.startswith("ERROR")]
    crashed = any(s in out for s in ("Segmentation", "signal", "core dumped", "terminate called"))
    c.check(rc != 0 and len(errors) >= 1 and len(set(errors)) == 1 and "hard/overlap" in errors[0] and not crashed,
            f"read_restart without the plugin, {np_} rank(s): exit {rc}, {errors[:1]}")
c.finish()
