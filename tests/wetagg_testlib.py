"""Helpers shared by WETAGG's deck and regression tests: run lmp with the plugin,
parse its output. Paths come from the environment that ctest sets (tests/CMakeLists.txt)."""
import os
import re
import subprocess
import sys
import tempfile

LMP = os.environ.get("WETAGG_LMP", "")
PLUGIN = os.environ.get("WETAGG_PLUGIN", "")
MPIRUN = os.environ.get("WETAGG_MPIRUN", "mpirun")
SOURCE = os.environ.get("WETAGG_SOURCE", os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def require_environment():
    for name, value in (("WETAGG_LMP", LMP), ("WETAGG_PLUGIN", PLUGIN)):
        if not value or not os.path.exists(value):
            sys.exit(f"FAIL: {name}='{value}' does not exist; run the tests through ctest")


def run_lmp(deck, variables=None, nprocs=1, workdir=None, timeout=1200):
    """Runs a deck (text) with -var plugin set; returns (returncode, screen output, workdir)."""
    require_environment()
    workdir = workdir or tempfile.mkdtemp(prefix="wetagg-", dir=os.getcwd())
    path = os.path.join(workdir, "in.test")
    with open(path, "w") as fh:
        fh.write(deck)
    variables = dict(variables or {})
    variables.setdefault("plugin", PLUGIN)
    args = [LMP, "-in", "in.test", "-log", "log.lammps"]
    for key, value in variables.items():
        args += ["-var", key, str(value)]
    if nprocs > 1:
        args = [MPIRUN, "-np", str(nprocs), "--oversubscribe"] + args
    proc = subprocess.run(args, cwd=workdir, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          text=True, timeout=timeout)
    return proc.returncode, proc.stdout, workdir


def run_ok(deck, **kw):
    rc, out, wd = run_lmp(deck, **kw)
    if rc != 0:
        print(out[-4000:])
        raise AssertionError(f"lmp exited with {rc}")
    return out, wd


def thermo(output):
    """All thermo rows of all runs as a list of dicts (keys from the header line)."""
    rows, header = [], None
    for line in output.splitlines():
        if line.startswith("WARNING"):
            continue    # LAMMPS prints warnings between the rows of a run
        words = line.split()
        if words and words[0] == "Step":
            header = words
            continue
        if header is None:
            continue
        if line.startswith("Loop time") or not words:
            header = None
            continue
        try:
            values = [float(w) for w in words]
        except ValueError:
            header = None
            continue
        if len(values) == len(header):
            rows.append(dict(zip(header, values)))
    return rows


def read_dump(path):
    """Last frame of a 'dump custom ... id ...' file as {id: [values...]} plus column names."""
    with open(path) as fh:
        lines = fh.read().splitlines()
    start = max(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[start].split()[2:]
    data = {}
    for l in lines[start + 1:]:
        w = l.split()
        data[int(w[0])] = [float(x) for x in w[1:]]
    return cols[1:], data


class Checks:
    """Collects named checks, prints each, exits non-zero if any failed."""

    def __init__(self):
        self.failed = 0
        self.passed = 0

    def check(self, ok, what):
        print(("PASS: " if ok else "FAIL: ") + what, flush=True)
        if ok:
            self.passed += 1
        else:
            self.failed += 1
        return ok

    def finish(self):
        print(f"{self.passed} passed, {self.failed} failed")
        sys.exit(1 if self.failed or not self.passed else 0)


def expect_error(checks, name, deck, needle):
    """A bad input must stop lmp with an ERROR naming the problem, never crash it."""
    rc, out, _ = run_lmp(deck, timeout=120)
    crashed = any(s in out for s in ("Segmentation", "signal", "core dumped", "terminate called"))
    ok = rc != 0 and "ERROR" in out and needle in out and not crashed
    if not ok:
        print(out[-2500:])
    checks.check(ok, f"{name}: exit {rc}, message contains '{needle}'")


PREAMBLE = """plugin load ${plugin}
wetagg
"""


def deck_start(dim=2, newton="on"):
    """The first lines of a hard-disk (or sphere) deck: the plugin, units, a periodic box's
    settings and ghost velocities, which pair_style hard/overlap needs."""
    return f"""{PREAMBLE}
units lj
dimension {dim}
atom_style sphere
boundary p p p
newton {newton}
comm_modify vel yes"""


def gas_deck(nx=20, ny=20, spacing=1.25, dim=2, newton="on", deform=True, temp=1.0, seed=8273,
             e="0.9", dt=0.01, extra_setup="", run="", data=None):
    """A small sheared (or resting) hard-disk/sphere gas on a lattice, or read from a
    data file (positions, velocities and IDs then do not depend on the rank count)."""
    if dim == 2:
        region = f"region box prism 0 {nx*spacing} 0 {ny*spacing} -0.5 0.5 0 0 0 units box"
        lattice = f"lattice sq {1.0/spacing**2} origin 0.5 0.5 0.0"
        fix2d = "fix 2d all enforce2d"
    else:
        region = f"region box prism 0 {nx*spacing} 0 {ny*spacing} 0 {nx*spacing} 0 0 0 units box"
        lattice = f"lattice sc {1.0/spacing**3} origin 0.5 0.5 0.5"
        fix2d = ""
    shear = f"velocity all ramp vx 0.0 {ny*spacing} y 0.0 {ny*spacing} sum yes units box\n" \
            "fix shear all deform 1 xy erate 1.0 remap v flip yes" if deform else ""
    if data:
        # a data file written with hard/overlap holds its Pair Coeffs: the style comes first
        build = f"pair_style hard/overlap\nread_data {data}"
        velocity = "fix shear all deform 1 xy erate 1.0 remap v flip yes" if deform else ""
    else:
        build = f"""{region}
create_box 2 box
{lattice}
create_atoms 1 box
set type 1 diameter 1.0
set type 1 mass 1.0"""
        velocity = f"velocity all create {temp} {seed} dist gaussian mom yes\n{shear}"
    return f"""{deck_start(dim, newton)}
{build}
pair_style hard/overlap
pair_coeff * * {e}
neighbor 0.3 bin
neigh_modify delay 0 every 1 check yes
{velocity}
fix move all nve
{fix2d}
timestep {dt}
{extra_setup}
{run}
"""


def turning_cluster(sweeps=1000):
    """A round 2D cluster of 96 touching unit disks in a 24 x 24 periodic box, turning slowly
    (velocities of a rigid rotation plus a random part, e = 0.5), with the contact solver at
    tolerance 1e-10: the lines from the box to the time step (no styles beyond the pair
    style). With a binder's drag it stays nearly rigid, so the step's fastest approach is
    tiny and the tolerance reaches down to the rounding of the velocities."""
    return f"""region box prism -12 12 -12 12 -0.5 0.5 0 0 0 units box
create_box 1 box
region ball sphere 0 0 0 5.6 units box
lattice sq 1.0 origin 0.5 0.5 0
create_atoms 1 region ball
set group all diameter 1.0
set group all mass 1.0
pair_style hard/overlap tolerance 1e-10 sweeps {sweeps}
pair_coeff * * 0.5
velocity all create 1.0 5511 dist gaussian mom yes rot yes loop geom
variable sx atom -0.3*y
variable sy atom 0.3*x
velocity all set v_sx v_sy NULL sum yes
timestep 0.0078125
"""
