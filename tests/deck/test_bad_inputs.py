"""Bad input, all styles, one table: every case must stop lmp with exactly one ERROR line
that names the offending value, a non-zero exit and no crash or hang (each run has a
timeout). Covers every argument and init-time check of every WETAGG style, wrong atom
styles, 2D/3D mismatches, groups that empty between or during runs, integrators that
collide with fix binder/stokes, recentring without fix deform and a plugin built for
another LAMMPS. A few cases run on 2 ranks too: an error on one rank must not hang the
other. The positive tests of each style stay in their own files."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import PREAMBLE, SOURCE, Checks, run_lmp  # noqa: E402

c = Checks()
WRONG_PLUGIN = os.environ.get("WETAGG_WRONG_PLUGIN", "")
TIMEOUT = 60    # seconds per run; every deck here takes well under one
CRASH = ("Segmentation", "signal", "core dumped", "terminate called", "Aborted", "free():",
         "double free", "Floating point exception", "Bus error", "AddressSanitizer")


# ------------------------------------------------------------------------------------------
# decks
# ------------------------------------------------------------------------------------------
def gas(lines, atom_style="sphere", comm="comm_modify vel yes", ntypes=1, run="run 10"):
    """20 random disks, fix nve, whatever 'lines' sets up (pair style, fixes)."""
    return f"""{PREAMBLE}
units lj
dimension 2
atom_style {atom_style}
{comm}
region box block 0 10 0 10 -0.5 0.5
create_box {ntypes} box
create_atoms 1 random 20 1234 NULL
{lines}
fix 1 all nve
{run}
"""


def pair(lines, **kw):
    return gas(lines, **kw)


STOKES = "fix drag all binder/stokes tau 0.02"


def cluster(dim=2, fix=STOKES, extra="", run="run 2", box="block", deform="", atom_style="sphere",
            before_fix=""):
    """A small cluster held by fix binder/stokes (a disk of 21 disks or a ball of 33
    spheres); 'deform' is the fix deform line of a sheared (prism) box."""
    z = "-0.5 0.5" if dim == 2 else "-6 6"
    region = (f"region box prism -6 6 -6 6 {z} 0 0 0 units box" if box == "prism"
              else f"region box block -6 6 -6 6 {z} units box")
    lattice = "lattice sq 1.0 origin 0.5 0.5 0" if dim == 2 else "lattice sc 1.0 origin 0.5 0.5 0.5"
    sphere = atom_style == "sphere"
    return f"""{PREAMBLE}
units lj
dimension {dim}
atom_style {atom_style}
boundary p p p
comm_modify vel yes
{region}
create_box 1 box
region ball sphere 0 0 0 2.2 units box
{lattice}
create_atoms 1 region ball
{"set group all diameter 1.0" if sphere else ""}
{"set group all mass 1.0" if sphere else "mass * 1.0"}
{"pair_style hard/overlap" if sphere else ""}
{"pair_coeff * * 1.0" if sphere else ""}
neighbor 0.3 bin
velocity all create 1.0 5511 dist gaussian mom yes rot yes loop geom
{deform}
{before_fix}
{fix}
{"fix 2d all enforce2d" if dim == 2 else ""}
timestep 0.01
{extra}
{run}
"""


SHEAR = "fix shear all deform 1 xy erate 0.5 remap v flip yes"


def bridges(fix, atom_style="sphere", comm="comm_modify vel yes cutoff 3.0", mapping="atom_modify map array",
            group="all", pre="", run="run 2", pair_style=True, dim=2, integrator="fix move all nve"):
    """Two touching disks (or spheres) and a fix binder/bridges on them."""
    sphere = atom_style == "sphere"
    z = "-0.5 0.5" if dim == 2 else "-10 10"
    return f"""{PREAMBLE}
units lj
dimension {dim}
atom_style {atom_style}
{mapping}
boundary p p p
{comm}
region box block -10 10 -10 10 {z} units box
create_box 1 box
create_atoms 1 single 0 0 0 units box
create_atoms 1 single 1 0 0 units box
{"set group all diameter 1.0" if sphere else "mass * 1.0"}
{"set group all mass 1.0" if sphere else ""}
group empty id 99
neighbor 0.3 bin
{integrator}
{"pair_style hard/overlap" if pair_style else ""}
{"pair_coeff * * 0.0" if pair_style else ""}
{pre}
fix br {group} binder/bridges {fix}
{run}
"""


def fragments(args, pre="", run="run 0"):
    """Two bridged disks and compute fragments (args: 'ID group fragments ...')."""
    return f"""{PREAMBLE}
units lj
dimension 2
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes cutoff 2.0
region box block -10 10 -10 10 -0.5 0.5 units box
create_box 1 box
create_atoms 1 single 0 0 0 units box
create_atoms 1 single 1 0 0 units box
set group all diameter 1.0
set group all mass 1.0
group empty id 99
pair_style hard/overlap
pair_coeff * * 0.0
neighbor 0.3 bin
fix move all nve/sphere disc
fix br all binder/bridges law constant tau 0.05 form 1e-6
compute {args}
{pre}
thermo_style custom step c_frag[1]
{run}
"""


def sheared_gas(run, deform=True):
    """36 disks in a Lees-Edwards box (or one at rest), for fix neighbor/shear."""
    return f"""{PREAMBLE}
units lj
dimension 2
atom_style sphere
comm_modify vel yes
region box prism 0 7.5 0 7.5 -0.5 0.5 0 0 0 units box
create_box 1 box
lattice sq {1.0 / 1.25 ** 2} origin 0.5 0.5 0.0
create_atoms 1 box
set type 1 diameter 1.0
set type 1 mass 1.0
pair_style hard/overlap
pair_coeff * * 0.9
neighbor 0.3 bin
velocity all create 1.0 8273 dist gaussian mom yes
{SHEAR if deform else ""}
fix move all nve
fix 2d all enforce2d
timestep 0.01
{run}
"""


# ------------------------------------------------------------------------------------------
# the table: (name, deck, fragments the message must contain[, options])
# options: nprocs (default 1), variables (-var for lmp)
# ------------------------------------------------------------------------------------------
CASES = []


def table2(**variables):
    """The shipped Table 2 deck, small and short, with its index variables set first."""
    settings = dict({"strain": 1, "da": 0.10}, **variables)
    with open(os.path.join(SOURCE, "examples", "agglomerate", "in.agglomerate")) as fh:
        return "".join(f"variable {k} index {v}\n" for k, v in settings.items()) + fh.read()


def table1(**variables):
    """The shipped Table 1 deck, small and short, with its index variables set first."""
    settings = dict({"strain": 0.2, "Ld": 20}, **variables)
    with open(os.path.join(SOURCE, "examples", "hopkins-louge", "in.hopkins-louge")) as fh:
        return "".join(f"variable {k} index {v}\n" for k, v in settings.items()) + fh.read()


def case(name, deck, needles, **options):
    CASES.append((name, deck, [needles] if isinstance(needles, str) else list(needles), options))


# --- loading the plugin, command wetagg ---------------------------------------------------
case("plugin for another LAMMPS version", "plugin load ${plugin}\nprint 'SHOULD NOT RUN'\n",
     ["compiled for LAMMPS", "20000101"], variables={"plugin": WRONG_PLUGIN})
case("plugin file missing (the deck's guard stops it)", PREAMBLE + "print 'SHOULD NOT RUN'\n",
     ["Unknown command", "wetagg"], variables={"plugin": "/nonexistent/wetaggplugin.so"})
case("wetagg with an argument", PREAMBLE + "wetagg 1\n", "takes no arguments, got '1'")

# --- the Table 2 deck's switches -----------------------------------------------------------
case("Table 2 deck: unknown binder", table2(binder="glue"), "binder glue is not rigid, bridges or both")
case("Table 2 deck: unknown bridge law", table2(binder="bridges", law="capillary"),
     "law capillary is not constant or lubrication")

case("Table 1 deck: negative bin size", table1(bins=-1), "bins -1 must be 0 (the LAMMPS default) or positive")
case("Table 1 deck: unknown rebuild rule", table1(rebuild="never"), "rebuild never is not every or shear")

# --- pair_style hard/overlap: settings, coefficients, init_style --------------------------
case("pair_style chains with rule overlap", pair("pair_style hard/overlap rule overlap chains yes\npair_coeff * * 0.5"),
     "chains yes needs rule contact")
case("pair_style chains without yes or no", pair("pair_style hard/overlap chains 1\npair_coeff * * 0.5"),
     "chains '1' is not 'yes' or 'no'")
case("pair_style reach negative", pair("pair_style hard/overlap reach -0.1\npair_coeff * * 0.5"),
     "reach -0.1 must lie in [0,1]")
case("pair_style reach beyond the neighbor skin", pair("pair_style hard/overlap reach 0.5\npair_coeff * * 0.5"),
     ["reach 0.5 needs a neighbor skin of at least 0.5", "the skin is 0.3"])
case("pair_style with a stray argument", pair("pair_style hard/overlap 2.5\npair_coeff * * 0.5"),
     "Unknown pair style hard/overlap keyword '2.5'")
case("pair_style keyword without value", pair("pair_style hard/overlap sweeps\npair_coeff * * 0.5"),
     "keyword 'sweeps' needs a value")
case("pair_style unknown rule", pair("pair_style hard/overlap rule sticky\npair_coeff * * 0.5"),
     "rule 'sticky' is not 'contact' or 'overlap'")
case("pair_style sweeps below 1", pair("pair_style hard/overlap sweeps 0\npair_coeff * * 0.5"),
     "sweeps 0 must be at least 1")
case("pair_style non-numeric sweeps", pair("pair_style hard/overlap sweeps many\npair_coeff * * 0.5"),
     "many")
case("pair_style tolerance out of range", pair("pair_style hard/overlap tolerance 2\npair_coeff * * 0.5"),
     "tolerance 2 must lie in (0,1)")
case("pair_style separate out of range", pair("pair_style hard/overlap separate 1.5\npair_coeff * * 0.5"),
     "separate 1.5 must lie in [0,1]")
case("pair_style separate without a binder", pair("pair_style hard/overlap separate 0.5\npair_coeff * * 0.5"),
     "acts on particles held by a fix binder/stokes, but there is none")
case("pair_style unknown network", pair("pair_style hard/overlap network all\npair_coeff * * 0.5"),
     "network 'all' is not 'whole' or 'layers'")
case("pair_style warm neither yes nor no", pair("pair_style hard/overlap warm 1\npair_coeff * * 0.5"),
     "warm '1' is not 'yes' or 'no'")
case("pair_style warm without a value", pair("pair_style hard/overlap warm"),
     "keyword 'warm' needs a value")
case("pair_style neighbors neither contacts, own nor lammps",
     pair("pair_style hard/overlap neighbors bin\npair_coeff * * 0.5"),
     "hard/overlap neighbors 'bin' is not 'contacts', 'own' or 'lammps'")
case("pair_style neighbors without a value", pair("pair_style hard/overlap neighbors"),
     "keyword 'neighbors' needs a value")
case("pair_coeff with too few arguments", pair("pair_style hard/overlap\npair_coeff 1 1"), "expects 'I J e'")
case("pair_coeff with too many arguments", pair("pair_style hard/overlap\npair_coeff 1 1 0.5 0.1"),
     "expects 'I J e'")
case("restitution above 1", pair("pair_style hard/overlap\npair_coeff 1 1 1.5"), "restitution 1.5 is outside [0,1]")
case("restitution below 0", pair("pair_style hard/overlap\npair_coeff 1 1 -0.2"), "restitution -0.2 is outside [0,1]")
case("non-numeric restitution", pair("pair_style hard/overlap\npair_coeff 1 1 abc"), "abc")
case("pair_coeff type out of range", pair("pair_style hard/overlap\npair_coeff 1 3 0.5"), "3")
case("coefficient I,J missing (no mixing)",
     pair("pair_style hard/overlap\npair_coeff 1 1 0.5\npair_coeff 2 2 0.5", ntypes=2), "atom types 1 and 2 is not set")
case("coefficient I,I missing", pair("pair_style hard/overlap\npair_coeff 1 1 0.5", ntypes=2),
     "pair coeffs are not set")
case("unknown material in file",
     pair("pair_style hard/overlap\npair_coeff * * wetagg_table2.restitution granular glass", ntypes=2),
     "no restitution for materials 'granular' and 'glass'")
case("wrong number of material names",
     pair("pair_style hard/overlap\npair_coeff * * wetagg_table2.restitution granular", ntypes=2),
     "one material name per atom type")
case("missing restitution file", pair("pair_style hard/overlap\npair_coeff * * no_such_file.restitution granular"),
     "no_such_file.restitution")
case("missing restitution file (2 ranks: Error::one on rank 0)",
     pair("pair_style hard/overlap\npair_coeff * * no_such_file.restitution granular"), "no_such_file.restitution",
     nprocs=2)
case("pair: no comm_modify vel yes", pair("pair_style hard/overlap\npair_coeff * * 0.5", comm=""),
     "comm_modify vel yes")
case("pair: atom_style atomic (no diameters)",
     pair("mass * 1.0\npair_style hard/overlap\npair_coeff * * 0.5", atom_style="atomic"), ["atom_style sphere", "atomic"])
case("pair: a particle of diameter 0",
     pair("set group all diameter 1.0\nset atom 3 diameter 0.0\npair_style hard/overlap\npair_coeff * * 0.5"),
     ["atom 3", "diameter 0"])

# --- fix hard/overlap/stats ----------------------------------------------------------------
case("stats fix without hard/overlap",
     pair("pair_style zero 1.0\npair_coeff * *\nfix s all hard/overlap/stats"), "requires pair style hard/overlap")
case("stats fix target out of range",
     pair("pair_style hard/overlap\npair_coeff * * 0.5\nfix s all hard/overlap/stats target 0.7"),
     "target 0.7 must lie in (0, 0.5)")
case("stats fix target without value",
     pair("pair_style hard/overlap\npair_coeff * * 0.5\nfix s all hard/overlap/stats target"),
     "keyword target needs a value")
case("stats fix growth not above 1",
     pair("pair_style hard/overlap\npair_coeff * * 0.5\nfix s all hard/overlap/stats growth 1"),
     "growth 1 must be larger than 1")
case("stats fix unknown keyword",
     pair("pair_style hard/overlap\npair_coeff * * 0.5\nfix s all hard/overlap/stats goal 0.1"),
     "Unknown fix hard/overlap/stats keyword: goal")

# --- fix binder/stokes ---------------------------------------------------------------------
case("stokes: non-positive tau", cluster(fix="fix drag all binder/stokes tau 0"), "tau 0 must be positive")
case("stokes: negative viscosity", cluster(fix="fix drag all binder/stokes viscosity -1"), "viscosity -1 must be positive")
case("stokes: beta below 1", cluster(fix="fix drag all binder/stokes viscosity 1 beta 0.9"), "beta 0.9 must be at least 1")
case("stokes: beta with tau", cluster(fix=STOKES + " beta 1.1"), "beta only enters tau from the viscosity")
case("stokes: neither tau nor viscosity", cluster(fix="fix drag all binder/stokes"), "needs exactly one of")
case("stokes: tau and viscosity", cluster(fix=STOKES + " viscosity 1"), "needs exactly one of")
case("stokes: unknown keyword", cluster(fix=STOKES + " drag 3"), "Unknown fix binder/stokes keyword 'drag'")
case("stokes: keyword without value", cluster(fix="fix drag all binder/stokes tau"), "keyword 'tau' needs a value")
case("stokes: non-numeric tau", cluster(fix="fix drag all binder/stokes tau fast"), "fast")
# LAMMPS itself refuses an unknown group before the style sees it; 29 Sep 2021 does not
# name the group, newer versions do
case("stokes: unknown group", cluster(fix="fix drag nosuch binder/stokes tau 0.02"), "group ID")
case("stokes: empty group", cluster(fix="group none empty\nfix drag none binder/stokes tau 0.02"), "group none is empty")
case("stokes: capture with no contacts", cluster(fix=STOKES + " capture 0 1"), "capture contacts 0 must be at least 1")
case("stokes: capture to a missing type", cluster(fix=STOKES + " capture 2 3"), "capture type 3 is not an atom type (1-1)")
case("stokes: capture to type 0", cluster(fix=STOKES + " capture 2 0"), "capture type 0 is not an atom type")
case("stokes: capture without a type", cluster(fix=STOKES + " capture 2"), "'capture' needs two values")
case("stokes: capture with a non-integer type", cluster(fix=STOKES + " capture 2 x"), ["Expected integer", "x"])
case("stokes: capture without hard/overlap",
     cluster(fix=STOKES + " capture 2 1", extra="pair_style zero 1.0\npair_coeff * *"),
     "capture needs pair_style hard/overlap")
case("stokes: viscosity with atom_style atomic",
     cluster(fix="fix drag all binder/stokes viscosity 1", atom_style="atomic"), ["viscosity needs per-atom diameters", "atom_style sphere"])
case("stokes: viscosity and a particle of diameter 0",
     cluster(fix="fix drag all binder/stokes viscosity 1", extra="pair_style none\nset atom 2 diameter 0.0"),
     ["atom 2", "diameter 0"])
# two integrators on one atom: fix binder/stokes moves its atoms itself
case("stokes: fix nve on the binder atoms too", cluster(extra="fix nve all nve"), ["also moves", "nve"])
case("stokes: fix nve/sphere defined first, on part of the group",
     cluster(before_fix="group some id <= 5\nfix spin some nve/sphere disc"), ["fix spin (nve/sphere) also moves 5"])
# fix rigid is not in the LAMMPS builds here (no RIGID package); fix move is another
# time integrator on the same atoms and takes the same check (Fix::time_integrate)
case("stokes: fix move on the binder atoms (as fix rigid would)",
     cluster(extra="fix hold all move linear 0 0 0"), ["fix hold (move) also moves"])
case("stokes: a second binder/stokes on the same atoms", cluster(extra="fix drag2 all binder/stokes tau 0.5"),
     "also moves")
# groups that empty: between runs (init) and during a run (a dynamic group)
case("stokes: group deleted between runs",
     cluster(fix="group wet id <= 8\ngroup dry subtract all wet\nfix drag wet binder/stokes tau 0.02\n"
                 "fix dry dry nve", run="run 1\ndelete_atoms group wet\nrun 1"), "group wet is empty")
case("stokes: dynamic group that empties during the run",
     cluster(fix="variable inside atom step<3\ngroup wet dynamic all var inside every 1\n"
                 "fix drag wet binder/stokes tau 0.02", run="run 6"), ["group wet became empty on step 4"])

# --- fix recenter/shear ----------------------------------------------------------------------
case("recenter: box at rest (block)", cluster(extra="fix c all recenter/shear"), "needs a Lees-Edwards box")
case("recenter: sheared-box geometry but no fix deform", cluster(box="prism", extra="fix c all recenter/shear"),
     "needs a Lees-Edwards box")
case("recenter: fix deform without remap v",
     cluster(box="prism", deform="fix shear all deform 1 xy erate 0.5 remap x", extra="fix c all recenter/shear"),
     ["needs a Lees-Edwards box", "remap v"])
case("recenter: with arguments", cluster(extra="fix c all recenter/shear 1"), "takes no arguments after the group, got '1'")
case("recenter: 3D box sheared in xz too",
     cluster(dim=3, box="prism", deform="fix shear all deform 1 xy erate 0.5 xz erate 0.1 remap v",
             extra="fix c all recenter/shear"), "simple shear by the xy tilt only")
case("recenter: box that also stretches",
     cluster(box="prism", deform="fix shear all deform 1 xy erate 0.5 x erate 0.1 remap v",
             extra="fix c all recenter/shear"), "changes its lengths")
case("recenter: box not periodic in x",
     cluster(box="prism", deform=SHEAR, extra="fix c all recenter/shear").replace("boundary p p p", "boundary f p p"),
     "periodic in x and y")
case("recenter: empty group",
     cluster(box="prism", deform=SHEAR, extra="group none empty\nfix c none recenter/shear"), "group none is empty")
case("recenter: group deleted between runs",
     cluster(box="prism", deform=SHEAR, fix="group core id <= 5\nfix move all nve",
             extra="fix c core recenter/shear", run="run 1\ndelete_atoms group core\nrun 1"), "group core is empty")
case("recenter: dynamic group that empties during the run",
     cluster(box="prism", deform=SHEAR, fix="fix move all nve",
             extra="variable inside atom step<3\ngroup core dynamic all var inside every 1\n"
                   "fix c core recenter/shear", run="run 6"), ["group core became empty on step 3"])

# --- fix neighbor/shear ------------------------------------------------------------------------
case("neighbor/shear on a group", sheared_gas("group half id <= 10\nfix nb half neighbor/shear\nrun 1"),
     "use group all, not half")
case("neighbor/shear with an argument", sheared_gas("fix nb all neighbor/shear 5\nrun 1"), "takes no arguments, got '5'")
case("neighbor/shear without skin", sheared_gas("neighbor 0.0 bin\nfix nb all neighbor/shear\nrun 1"),
     "needs a positive neighbor skin, got 0")

# --- compute agglomerate ---------------------------------------------------------------------
case("agglomerate: d0 negative", cluster(extra="compute s all agglomerate d0 -1\nthermo_style custom step c_s[1]"),
     "d0 -1 must be positive")
case("agglomerate: d0 without value", cluster(extra="compute s all agglomerate d0"), "keyword d0 needs a value")
case("agglomerate: unknown keyword", cluster(extra="compute s all agglomerate size 2"),
     "Unknown compute agglomerate keyword 'size'")
case("agglomerate: atom_style atomic",
     cluster(atom_style="atomic", extra="compute s all agglomerate\nthermo_style custom step c_s[1]"),
     ["needs per-atom diameters", "atom_style sphere"])
case("agglomerate: empty group",
     cluster(extra="group none empty\ncompute s none agglomerate\nthermo_style custom step c_s[1]"), "group none is empty")
case("agglomerate: group deleted between runs",
     cluster(fix="group core id <= 5\nfix move all nve",
             extra="compute s core agglomerate\nthermo_style custom step c_s[1]",
             run="run 1\ndelete_atoms group core\nrun 1"), "group core is empty")
case("agglomerate: dynamic group that empties during the run",
     cluster(fix="fix move all nve", extra="variable inside atom step<3\ngroup core dynamic all var inside every 1\n"
             "compute s core agglomerate\nthermo_style custom step c_s[1]\nthermo 1", run="run 6"), "group core is empty")

# --- fix binder/bridges ----------------------------------------------------------------------
CONST = "law constant tau 0.1"
case("bridges: tau 0", bridges("law constant tau 0"), "tau 0 must be positive")
case("bridges: negative tau", bridges("law constant tau -1"), "tau -1 must be positive")
case("bridges: viscosity 0", bridges("law lubrication viscosity 0 hmin 0.01"), "viscosity 0 must be positive")
case("bridges: negative viscosity", bridges("law lubrication viscosity -2 hmin 0.01"), "viscosity -2 must be positive")
case("bridges: hmin 0", bridges("law lubrication viscosity 1 hmin 0"), "hmin 0 must be positive")
case("bridges: negative rupture", bridges(CONST + " rupture -0.1"), "rupture -0.1 must be a gap >= 0")
case("bridges: negative form", bridges(CONST + " form -0.01"), "form -0.01 must be >= 0")
case("bridges: form above rupture", bridges(CONST + " rupture 0.01 form 0.02"), "form 0.02 exceeds rupture 0.01")
case("bridges: form above skin", bridges(CONST + " form 0.5"), "form 0.5 exceeds the neighbor skin 0.3")
case("bridges: tolerance 1", bridges(CONST + " tolerance 1"), "tolerance 1 must lie in (0,1)")
case("bridges: tolerance 0", bridges(CONST + " tolerance 0"), "tolerance 0 must lie in (0,1)")
case("bridges: iterations 0", bridges(CONST + " iterations 0"), "iterations 0 must be at least 1")
case("bridges: non-integer iterations", bridges(CONST + " iterations 2.5"), "2.5")
case("bridges: tangential maybe", bridges(CONST + " tangential maybe"), "tangential 'maybe' is not 'yes' or 'no'")
case("bridges: contacts maybe", bridges(CONST + " contacts maybe"), "contacts 'maybe' is not 'yes' or 'no'")
case("bridges: centripetal 1", bridges(CONST + " centripetal 1"), "centripetal '1' is not 'yes' or 'no'")
case("bridges: speculative on", bridges(CONST + " speculative on"), "speculative 'on' is not 'yes' or 'no'")
case("bridges: forces 2", bridges(CONST + " forces 2"), "forces '2' is not 'yes' or 'no'")
case("bridges: forces yes with fix binder/stokes integrating the group",
     bridges(CONST + " forces yes", integrator="fix drag all binder/stokes tau 0.02"),
     "forces yes: fix drag (binder/stokes) integrates 2 atoms of group all")
case("bridges: unknown keyword", bridges(CONST + " capillary 1"), "Unknown fix binder/bridges keyword 'capillary'")
case("bridges: keyword without value", bridges(CONST + " rupture"), "keyword 'rupture' needs a value")
case("bridges: unknown law", bridges("law sticky tau 0.1"), "Unknown fix binder/bridges law 'sticky'")
case("bridges: no law", bridges("tau 0.1"),
     ["needs 'law constant tau T' or 'law lubrication viscosity MU hmin H'", "got 'tau'"])
case("bridges: constant without tau", bridges("law constant rupture 0.1"), "law constant needs 'tau T'")
case("bridges: lubrication without hmin", bridges("law lubrication viscosity 1"),
     "law lubrication needs 'viscosity MU' and 'hmin H'")
case("bridges: constant with viscosity", bridges("law constant tau 0.1 viscosity 1"), "law constant takes tau, not viscosity")
case("bridges: lubrication with tau", bridges("law lubrication viscosity 1 hmin 0.01 tau 1"),
     "law lubrication takes viscosity and hmin, not tau")
case("bridges: atom_style atomic (no spin)", bridges(CONST, atom_style="atomic", pair_style=False),
     ["needs per-atom spin (atom_style sphere)", "atomic"])
case("bridges: atom_style ellipsoid (no radius, no omega)",
     bridges(CONST, atom_style="ellipsoid", pair_style=False, integrator="").replace("mass * 1.0", "set group all mass 1.0"),
     ["needs per-atom spin (atom_style sphere)", "ellipsoid"])
case("bridges: no atom map", bridges(CONST, mapping=""), "needs an atom map")
case("bridges: empty group", bridges(CONST, group="empty"), "group empty is empty")
case("bridges: dynamic group", bridges(CONST, group="moving", pre="group moving dynamic all every 1"),
     "group moving is dynamic")
case("bridges: no ghost velocities", bridges(CONST, comm="", pair_style=False), "comm_modify vel yes")
case("bridges: no pair style (no contact list)", bridges(CONST, pair_style=False),
     "neighbor list cutoff 0 is below the largest diameter plus skin 1.3")
case("bridges: ghost cutoff below the rupture reach", bridges(CONST + " rupture 0.5", comm="comm_modify vel yes"),
     "ghost cutoff 1.3 is too small for bridges up to the rupture distance: need largest diameter 1 + "
     "rupture 0.5 + skin 0.3 = 1.8")
# (without the pair style, which refuses point particles first)
case("bridges: a bridged atom of diameter 0", bridges(CONST, pre="set atom 2 diameter 0.0", pair_style=False),
     "atom 2 has diameter 0 and mass")
case("bridges: a bridged atom of diameter 0 (2 ranks: Error::one on its owner)",
     bridges(CONST, pre="set atom 2 diameter 0.0", pair_style=False), "atom 2 has diameter 0 and mass", nprocs=2)
case("bridges: capture with no contacts", bridges(CONST + " capture 0 1"), "capture contacts 0 must be at least 1")
case("bridges: capture to a missing type", bridges(CONST + " capture 2 3"), "capture type 3 is not an atom type (1-1)")
case("bridges: capture without a type", bridges(CONST + " capture 2"), "'capture' needs two values")
case("bridges: capture without hard/overlap",
     bridges(CONST + " capture 2 1", pre="pair_style zero 1.0\npair_coeff * *", pair_style=False),
     "capture needs pair_style hard/overlap")
# 2D/3D: the bridges take a disc's inertia in 2D, a sphere's in 3D; a disc integrator in 3D
# is refused by LAMMPS itself
case("bridges: fix nve/sphere disc in 3D", bridges(CONST, dim=3, integrator="fix move all nve/sphere disc"),
     ["nve/sphere disc", "2d"])
# a partner that leaves the ghost region (no rupture, lubrication: the drag fades with the
# gap) on 2 ranks, the pair straddling the processor boundary: Error::one naming both IDs
case("bridges: partner beyond the ghost cutoff (2 ranks)",
     bridges("law lubrication viscosity 0.001 hmin 0.01 form 0.01", comm="comm_modify vel yes",
             pre="velocity all set -2 0 0\ngroup g2 id 2\nvelocity g2 set 2 0 0\ndisplace_atoms all move -0.5 0 0",
             run="timestep 0.05\nrun 200"), "partner atom 2 of a bridge of atom 1", nprocs=2)

# --- compute fragments -----------------------------------------------------------------------
case("fragments: unknown fix ID", fragments("frag all fragments nosuch"), "no fix with ID 'nosuch'")
case("fragments: fix of another style", fragments("frag all fragments move"),
     "fix move is of style 'nve/sphere', not binder/bridges")
case("fragments: no fix ID", fragments("frag all fragments"), "needs the ID of a fix binder/bridges")
case("fragments: unknown keyword", fragments("frag all fragments br mass 1.0"), "Unknown compute fragments keyword 'mass'")
case("fragments: keyword without value", fragments("frag all fragments br mass0"), "keyword mass0 needs a value")
case("fragments: mass0 0", fragments("frag all fragments br mass0 0"), "mass0 0 must be positive")
case("fragments: negative mass0", fragments("frag all fragments br mass0 -2.5"), "mass0 -2.5 must be positive")
case("fragments: negative d0", fragments("frag all fragments br d0 -1"), "d0 -1 must be positive")
case("fragments: empty group", fragments("frag empty fragments br"), "group empty is empty")
case("fragments: bridges fix removed before the run", fragments("frag all fragments br", pre="unfix br"),
     "no fix with ID 'br'")
case("fragments: group deleted between runs",
     fragments("frag some fragments br mass0 1 d0 1", run="run 1\ndelete_atoms group some\nrun 1").replace(
         "group empty id 99", "group empty id 99\ngroup some id 2"),
     "group some is empty")


# a few more on 2 ranks: Error::all at init, Error::one on the rank owning a bad atom, an
# error in the middle of a run, and the version check before any style exists
ON_TWO_RANKS = ("plugin for another LAMMPS version", "pair: a particle of diameter 0",
                "stokes: viscosity and a particle of diameter 0", "stokes: fix nve on the binder atoms too",
                "stokes: dynamic group that empties during the run",
                "recenter: dynamic group that empties during the run")
for name, deck, needles, options in list(CASES):
    if name in ON_TWO_RANKS:
        CASES.append((name + ", again on 2 ranks", deck, needles, dict(options, nprocs=2)))
assert sum(1 for n, *_ in CASES if n.endswith(", again on 2 ranks")) == len(ON_TWO_RANKS)

# ------------------------------------------------------------------------------------------
# controls: each deck builder, with good input, runs; so a case fails for its bad input only
# ------------------------------------------------------------------------------------------
CONTROLS = [
    ("Table 2 deck, bridges with the lubrication law", table2(binder="bridges", law="lubrication", rupture=0.3)),
    ("Table 1 deck, fix neighbor/shear with bins of the list cutoff", table1(rebuild="shear", skin=0.5, bins=1.5)),
    ("pair_coeff from the shipped potential file",
     pair("pair_style hard/overlap\npair_coeff * * wetagg_table2.restitution granular agglomerate\n"
          "set type 1 diameter 1.0", ntypes=2)),
    ("binder/stokes cluster, 2D", cluster()),
    ("binder/stokes cluster, 3D, with compute agglomerate",
     cluster(dim=3, extra="compute s all agglomerate\nthermo_style custom step c_s[1]")),
    ("binder/stokes on a dynamic group that stays filled",
     cluster(fix="variable inside atom step<100\ngroup wet dynamic all var inside every 1\n"
                 "fix drag wet binder/stokes tau 0.02", run="run 6")),
    ("recenter/shear in a Lees-Edwards box", cluster(box="prism", deform=SHEAR, extra="fix c all recenter/shear")),
    ("fix neighbor/shear", sheared_gas("fix nb all neighbor/shear\nrun 1")),
    ("pair_style hard/overlap chains yes in a sheared gas",
     sheared_gas("pair_style hard/overlap chains yes\npair_coeff * * 0.9\nrun 5")),
    ("pair_style hard/overlap reach at the skin in a sheared gas",
     sheared_gas("pair_style hard/overlap reach 0.3\npair_coeff * * 0.9\nrun 5")),
    ("fix binder/bridges", bridges(CONST)),
    ("compute fragments", fragments("frag all fragments br")),
]


def control(name, deck):
    rc, out, _ = run_lmp(deck, timeout=TIMEOUT)
    ok = rc == 0 and not any(l.startswith("ERROR") for l in out.splitlines())
    if not ok:
        print(out[-3000:])
    c.check(ok, f"control, good input runs: {name} (exit {rc})")


# ------------------------------------------------------------------------------------------
def aborted_in_open_mpi(out):
    """Under the sanitizers (tools/run_sanitized.sh preloads ASan into lmp, and with the
    environment into mpiexec and a singleton's helper too) an error can end in MPI_Abort (one
    rank's error on several ranks, or Error::one on one),
    during which Open MPI's own runtime (orte/pmix, in mpiexec or in a rank) trips ASan with a
    heap-use-after-free, and the job is then killed with SIGABRT. That is Open MPI's, not the
    package's: accepted only if every sanitizer report is in Open MPI's libraries and none
    in the plugin, and there is no UBSan finding."""
    if "libasan" not in os.environ.get("LD_PRELOAD", "") or "runtime error" in out:
        return False
    reports = [r.split("SUMMARY: AddressSanitizer")[0] for r in out.split("ERROR: AddressSanitizer")[1:]]
    in_open_mpi = all(("libopen-rte" in r or "libpmix" in r or "openmpi" in r) and "wetaggplugin" not in r
                      for r in reports)
    aborted = "MPI_Abort" in out or "Forwarding signal" in out or "Signal: Aborted" in out or bool(reports)
    return in_open_mpi and aborted


def judge(name, deck, needles, nprocs=1, variables=None):
    try:
        rc, out, _ = run_lmp(deck, variables=variables, nprocs=nprocs, timeout=TIMEOUT)
    except Exception as err:    # subprocess.TimeoutExpired: a hang
        c.check(False, f"{name}: no result within {TIMEOUT} s ({type(err).__name__})")
        return
    errors = [l for l in out.splitlines() if l.startswith("ERROR")]
    crash = [s for s in CRASH if s in out]
    # the sanitizers' MPI_Abort path (see aborted_in_open_mpi): crash text and SIGABRT are
    # Open MPI's; the ERROR line is still required
    open_mpi_abort = bool(crash or rc < 0) and aborted_in_open_mpi(out)
    if open_mpi_abort:    # only the words of that path are forgiven, not a segfault or terminate
        crash = [w for w in crash if w not in ("signal", "Aborted", "AddressSanitizer", "core dumped")]
    missing = [n for n in needles if not any(n in l for l in errors)]
    ok = (rc > 0 or (rc < 0 and open_mpi_abort)) and len(errors) == 1 and not crash and not missing
    if not ok:
        print(out[-3000:])
    where = f" [{nprocs} ranks]" if nprocs > 1 else ""
    c.check(ok, f"{name}{where}: exit {rc}, {len(errors)} ERROR line(s)"
                + (f", crash text {crash}" if crash else "")
                + (f", missing {missing}" if missing else f", names {needles}"))


assert os.path.exists(WRONG_PLUGIN), f"WETAGG_WRONG_PLUGIN='{WRONG_PLUGIN}' does not exist"
names = [n for n, _, _, _ in CASES]
assert len(names) == len(set(names)), "case names must be unique"
print(f"{len(CASES)} bad-input cases, {sum(1 for *_, o in CASES if o.get('nprocs', 1) > 1)} of them on 2 ranks",
      flush=True)
only = os.environ.get("WETAGG_CASE", "")    # a substring: run the matching cases alone
for name, deck in CONTROLS:
    if not only:
        control(name, deck)
for name, deck, needles, options in CASES:
    if only and only not in name:
        continue
    judge(name, deck, needles, **options)
c.finish()
