"""examples/agglomerate/breakage.py on a tiny grid (St_def 0.2 and 2, d_a 0.10, 2 seeds, 4
strain units, rupture gap 0.001 d so that some agglomerates break within the run: at St_def
2 both runs end at m_a/m_a0 0.54-0.76 on session 13's code; after 2 strain units, the
length used before, both ended at 0.907, just above the experiments' 0.9, so the broken
path went unexercised when the trajectory moved within the solver tolerance): every
case runs with the bridge model and the rupture gap asked for (the lubrication law's cases
and those of another deck variable, --var, are named apart); the Table 3 and Table 4
cells (number unbroken, E and m_a/m_a0 over the unbroken) agree with what the test reads
itself from each case's agg.fragments.dat; run again, nothing is rerun; a bad rupture gap
is refused with an ERROR.

  python3 tests/tools/test_breakage.py

About 15 s (one LAMMPS process at a time)."""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

TESTS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SOURCE = os.path.dirname(TESTS)
os.environ.setdefault("WETAGG_LMP", os.path.join(os.environ.get("WETAGG_CACHE", os.path.expanduser(
    "~/.cache/wetagg")), "build-stable", "lmp"))
os.environ.setdefault("WETAGG_PLUGIN", os.path.join(SOURCE, "build-stable", "wetaggplugin.so"))
sys.path.insert(0, TESTS)
from wetagg_testlib import Checks, require_environment  # noqa: E402

require_environment()
c = Checks()
SCRIPT = os.path.join(SOURCE, "examples", "agglomerate", "breakage.py")
STRAIN = 4
GRID = ["--St", "0.2", "2", "--table3-St", "2", "--seeds", "20011", "31337", "--strain", str(STRAIN), "--da", "0.10",
        "--rupture", "0.001", "--jobs", "1"]
CASES = {st: [f"St{st}_da0.1_seed{seed}_bridges_rupture0.001" for seed in (20011, 31337)] for st in ("0.2", "2")}


def run(outdir, *args):
    p = subprocess.run(["/usr/bin/python3", SCRIPT, *args, "--outdir", outdir], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True, timeout=600, stdin=subprocess.DEVNULL)
    return p.returncode, p.stdout, p.stderr


def fragments(outdir, name):
    rows = []
    for line in open(os.path.join(outdir, name, "agg.fragments.dat")):
        if line.strip() and not line.startswith("#"):
            rows.append([float(x) for x in line.split()])
    return rows


def state(rows, t):
    """(broken, E, m_a/m_a0) at the row nearest to strain t, read independently."""
    row = min(rows, key=lambda r: abs(r[1] - t))
    return row[3] < 0.9, row[7], row[3]


def expected_cells(states):
    unbroken = [s for s in states if not s[0]]
    return len(unbroken), [s[1] for s in unbroken], [s[2] for s in unbroken]


def numbers(cell):
    return [float(x) for x in re.findall(r"-?\d+\.\d+", cell)]


tmp = tempfile.mkdtemp(prefix="wetagg-breakage-", dir=os.environ.get("TMPDIR", "/tmp"))
out = os.path.join(tmp, "study")
rc, stdout, stderr = run(out, *GRID)
c.check(rc == 0, f"breakage.py ran the grid (exit {rc})")
if rc != 0:
    print(stdout[-2000:], stderr[-3000:])
    c.finish()
for st, names in CASES.items():
    for name in names:
        try:
            command = json.load(open(os.path.join(out, name, "sweep.json")))["command"]
        except (OSError, ValueError, KeyError):
            command = []
        joined = " ".join(command)
        c.check("-var binder bridges" in joined and "-var rupture 0.001" in joined,
                f"{name}: run with the bridge model and rupture 0.001 ({joined[-80:]!r})")
table = open(os.path.join(out, "breakage.md")).read()
c.check(os.path.getsize(os.path.join(out, "breakage.png")) > 1000, "breakage.png written")

# Table 4 rows: St_def, E, m_a/m_a0, unbroken
broken_any = False
for st, names in CASES.items():
    states = [state(fragments(out, n), float(STRAIN)) for n in names]
    n_unbroken, e, m = expected_cells(states)
    broken_any |= n_unbroken < len(states)
    row = re.search(rf"^\| {re.escape(st)} \| ([^|]+) \| ([^|]+) \| (\d+) of 2 \|", table.split("Table 4")[1], re.M)
    c.check(row is not None and int(row.group(3)) == n_unbroken,
            f"Table 4, St_def {st}: {row.group(3) if row else '?'} unbroken of 2, read from the fragment files "
            f"{n_unbroken}")
    if row and n_unbroken:
        mean_e, mean_m = sum(e) / len(e), sum(m) / len(m)
        c.check(abs(numbers(row.group(1))[0] - mean_e) < 6e-4 and abs(numbers(row.group(2))[0] - mean_m) < 6e-4,
                f"Table 4, St_def {st}: E {row.group(1).strip()} and m_a/m_a0 {row.group(2).strip()} are the means "
                f"over the unbroken ({mean_e:.4f}, {mean_m:.4f})")
    elif row:
        c.check(row.group(1).strip() == "—" and row.group(2).strip() == "—",
                f"Table 4, St_def {st}: no unbroken run, dashes")
c.check(broken_any, "the tiny rupture gap broke at least one agglomerate (so the broken path is exercised)")

# Table 3 rows (St_def 2) every tenth of the run
rows3 = re.findall(r"^\| ([0-9.]+) \| [^|]+ \| [^|]+ \| (\d+) of 2 \|", table.split("Table 3")[1].split("Table 4")[0], re.M)
want = [expected_cells([state(fragments(out, n), float(t)) for n in CASES["2"]])[0] for t, _ in rows3]
c.check(len(rows3) == 10 and [int(u) for _, u in rows3] == want,
        f"Table 3: ten rows, unbroken counts {[int(u) for _, u in rows3]} as read from the files {want}")

# resume: nothing reruns
mtimes = {n: os.stat(os.path.join(out, n, "log.lammps")).st_mtime_ns for ns in CASES.values() for n in ns}
rc, stdout, stderr = run(out, *GRID)
again = {n: os.stat(os.path.join(out, n, "log.lammps")).st_mtime_ns for ns in CASES.values() for n in ns}
c.check(rc == 0 and again == mtimes and "0 to run" in stderr, f"second run reruns nothing (exit {rc})")

rc, stdout, stderr = run(out, *GRID, "--law", "lubrication", "--dry-run")
c.check(rc == 0 and stdout.count("_bridges_rupture0.001_lawlubrication_hmin0.01") == 4 and "4 to run" in stdout,
        f"--law lubrication: its own four cases, named after the law and hmin (exit {rc})")

rc, stdout, stderr = run(out, *GRID, "--var", "centripetal", "yes", "--dry-run")
c.check(rc == 0 and stdout.count("_bridges_rupture0.001_centripetalyes ") == 4 and "4 to run" in stdout,
        f"--var centripetal yes: its own four cases, named after the variable (exit {rc})")

rc, stdout, stderr = run(os.path.join(tmp, "bad"), *GRID[:-4], "--rupture", "-1")
c.check(rc != 0 and "ERROR: --rupture -1 must be positive" in stdout + stderr,
        f"--rupture -1 refused with an ERROR (exit {rc}: {(stdout + stderr).strip()[-80:]!r})")
if c.failed == 0:
    shutil.rmtree(tmp, ignore_errors=True)
c.finish()
