"""examples/agglomerate/sweep.py on a tiny grid (2 St_def x d_a 0.10 x 2 seeds, 2 strain
units per run): it runs every case and writes the figures, tables and results.csv (which
compare_models.py reads); run again, it reruns
nothing; a second sweep on a directory in use is refused; --model reaches the deck as
-var binder and --var NAME VALUE as -var NAME VALUE; after a SIGINT to the sweep once its first case has finished, it stops its
LAMMPS child, keeps the finished case, and the next invocation runs only the unfinished
ones; a Ctrl-C on a terminal (SIGINT to the whole process group, two jobs) leaves no LAMMPS
process and no case wrongly finished or failed.

  python3 tests/tools/test_sweep.py

WETAGG_LMP and WETAGG_PLUGIN default to ~/.cache/wetagg/build-stable/lmp and
build-stable/wetaggplugin.so. About 25 s (at most 2 LAMMPS processes at once, mostly 1).
Temporary files go to a wetagg-sweep-* directory under $TMPDIR, removed if all passed."""
import fcntl
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

TESTS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SOURCE = os.path.dirname(TESTS)
os.environ.setdefault("WETAGG_LMP", os.path.join(os.environ.get("WETAGG_CACHE", os.path.expanduser(
    "~/.cache/wetagg")), "build-stable", "lmp"))
os.environ.setdefault("WETAGG_PLUGIN", os.path.join(SOURCE, "build-stable", "wetaggplugin.so"))
sys.path.insert(0, TESTS)
from wetagg_testlib import Checks, require_environment  # noqa: E402

require_environment()
c = Checks()
SWEEP = os.path.join(SOURCE, "examples", "agglomerate", "sweep.py")
GRID = ["--St", "0.2", "2", "--da", "0.10", "--seeds", "20011", "31337", "--strain", "2", "--jobs", "1"]
CASES = [f"St{st}_da0.1_seed{seed}" for st in ("0.2", "2") for seed in (20011, 31337)]


def sweep(outdir, *extra, grid=GRID, timeout=300):
    """Runs sweep.py to the end; returns (exit code, stdout, stderr)."""
    p = subprocess.run([sys.executable, SWEEP, *grid, "--outdir", outdir, *extra], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True, timeout=timeout, stdin=subprocess.DEVNULL)
    return p.returncode, p.stdout, p.stderr


def logs(outdir):
    """{case: mtime of its log.lammps} for the cases that have one."""
    out = {}
    for name in CASES:
        path = os.path.join(outdir, name, "log.lammps")
        if os.path.exists(path):
            out[name] = os.stat(path).st_mtime_ns
    return out


def finished(outdir):
    """The cases whose log has the deck's final line."""
    names = []
    for name in CASES:
        path = os.path.join(outdir, name, "log.lammps")
        if os.path.exists(path) and any(l.startswith("WETAGG done ") for l in open(path, errors="replace")):
            names.append(name)
    return names


def lmp_in(outdir):
    """PIDs of processes whose working directory is under outdir (LAMMPS children left)."""
    pids = []
    for pid in os.listdir("/proc"):
        try:
            if pid.isdigit() and os.readlink(f"/proc/{pid}/cwd").startswith(outdir):
                pids.append(int(pid))
        except OSError:
            pass
    return pids


work = tempfile.mkdtemp(prefix="wetagg-sweep-")

# 1. the whole grid, then the same command again: nothing is rerun
out1 = os.path.join(work, "full")
t0 = time.time()
rc, out, err = sweep(out1)
c.check(rc == 0, f"first run exits 0 (got {rc}, {time.time() - t0:.0f} s)")
if rc != 0:
    print(out[-3000:], err[-3000:])
c.check(sorted(finished(out1)) == sorted(CASES), f"every case finished ({len(finished(out1))} of {len(CASES)})")
c.check("4 cases in" in err and "0 already finished, 4 to run" in err, "first run: 0 finished, 4 to run")
c.check(err.count(" finished in ") == 4, "first run: one progress line per finished case (stderr not a tty)")
c.check("left ~" in err and "elapsed" in err, "progress lines give elapsed and time left")
for name in ("fig8.png", "fig8_sizes.png", "fig9.png", "tables.md"):
    path = os.path.join(out1, name)
    c.check(os.path.exists(path) and os.path.getsize(path) > 0, f"{name} written")
table = open(os.path.join(out1, "tables.md")).read() if os.path.exists(os.path.join(out1, "tables.md")) else ""
c.check("## E, d_a = 0.1" in table and "## gyration aspect ratio, d_a = 0.1" in table and "St*" in table,
        "tables.md has the E, aspect ratio and St* tables")
rows = [l for l in table.split("## gyration")[0].splitlines() if l.startswith("| 0.2 |")]
c.check(bool(rows) and "[" in rows[0], "with 2 seeds a cell gives mean [min, max]")
c.check("## E, d_a = 0.1" in out, "the tables are printed")
# results.csv: one line per case, its E at the last strain that of the case's shape file
results = os.path.join(out1, "results.csv")
lines = open(results).read().splitlines() if os.path.exists(results) else []
head = lines[0].split(",") if lines else []
c.check(len(lines) == 5 and head[:5] == ["model", "St_def", "d_a", "d_a_over_d_p", "seed"] and "E_2" in head,
        f"results.csv: a header and one line per case ({len(lines)} lines)")
if len(lines) == 5:
    row = dict(zip(head, lines[1].split(",")))
    name = f"St{row['St_def']}_da{row['d_a']}_seed{row['seed']}"
    shape = [l.split() for l in open(os.path.join(out1, name, "agg.shape.dat")) if l.strip() and l[0] != "#"]
    nearest = min(shape, key=lambda r: abs(float(r[1]) - 2.0))
    c.check(row["model"] == "rigid" and abs(float(row["E_2"]) - float(nearest[2])) < 1e-5,
            f"results.csv: E_2 of {name} is its shape file's E at strain 2 ({row['E_2']} vs {nearest[2]})")
compare = os.path.join(SOURCE, "examples", "agglomerate", "compare_models.py")
figure = os.path.join(work, "models.png")
p = subprocess.run([sys.executable, compare, "--rigid", results, "--bridges", out1, "--strain", "2", "--out", figure],
                   stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
c.check(p.returncode == 0 and os.path.getsize(figure) > 0 if os.path.exists(figure) else False,
        f"compare_models.py draws from a results CSV and a sweep folder ({p.returncode}: {p.stdout[-200:]})")
p = subprocess.run([sys.executable, compare, "--rigid", results, "--strain", "50", "--out", figure],
                   stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
c.check(p.returncode != 0 and "ERROR:" in p.stdout and "E_50" in p.stdout,
        f"compare_models.py: a strain the CSV lacks is an ERROR naming the column ({p.stdout.strip()[-120:]})")
before = logs(out1)
rc, out, err = sweep(out1)
c.check(rc == 0 and "4 already finished, 0 to run" in err, f"second run: exits 0, all 4 already finished ({rc})")
c.check(logs(out1) == before, "second run: no case rerun (logs untouched)")
c.check(os.path.exists(os.path.join(out1, "fig9.png")), "second run: figures written again")
rc, out, err = sweep(out1, "--dry-run")
c.check(rc == 0 and out.count("finished (") == 4 and "4 finished, 0 to run" in out, "dry run lists 4 finished")

# a sweep already running in the directory (its lock held, here by this test): refused
with open(os.path.join(out1, ".sweep.lock"), "w") as lock:
    fcntl.flock(lock, fcntl.LOCK_EX)
    rc, out, err = sweep(out1)
    c.check(rc != 0 and "another sweep is running" in err, f"second sweep on a locked directory refused ({rc})")
    rc, out, err = sweep(out1, "--dry-run")
    c.check(rc == 0 and "a sweep is running in" in out, "dry run says a sweep is running")
c.check(logs(out1) == before, "the refused sweep touched nothing")

cmd = json.load(open(os.path.join(out1, CASES[0], "sweep.json")))["command"]
c.check("binder" not in cmd and cmd[cmd.index("seed") + 1] == "20011", "no -var binder without --model; seed passed")

# --model: passed as -var binder, and part of the directory and output names ("rigid" is
# the deck's name for the paper's model, so the run is valid with or without the variable);
# --var: any other deck variable, likewise (eg 0.5 is the deck's default)
out3 = os.path.join(work, "model")
rc, out, err = sweep(out3, "--model", "rigid", "--var", "eg", "0.5",
                     grid=["--St", "0.2", "--da", "0.10", "--seeds", "777", "--strain", "1", "--jobs", "1"])
wd = os.path.join(out3, "St0.2_da0.1_seed777_rigid_eg0.5")
cmd = json.load(open(os.path.join(wd, "sweep.json")))["command"] if os.path.exists(wd) else []
c.check(rc == 0 and cmd[-6:] == ["-var", "binder", "rigid", "-var", "eg", "0.5"],
        f"--model rigid --var eg 0.5: both passed, in the directory's name ({rc})")
c.check(os.path.exists(os.path.join(out3, "fig9_rigid_eg0.5.png")), "--model, --var: outputs named after them")

# 2. interrupted after the first finished case, then resumed
out2 = os.path.join(work, "interrupted")
p = subprocess.Popen([sys.executable, SWEEP, *GRID, "--outdir", out2], stdout=subprocess.PIPE,
                     stderr=subprocess.PIPE, text=True, stdin=subprocess.DEVNULL)
first = None
deadline = time.time() + 200
lines = []
while time.time() < deadline:
    line = p.stderr.readline()
    if not line:
        break
    lines.append(line)
    if " finished in " in line:
        first = line.split()[1]
        break
# the next case starts at once: interrupt it mid-way (its log is there)
while first and time.time() < deadline and len(logs(out2)) < 2:
    time.sleep(0.05)
started = set(logs(out2))
p.send_signal(signal.SIGINT)
try:
    rest_out, rest_err = p.communicate(timeout=60)
except subprocess.TimeoutExpired:
    p.kill()
    rest_out, rest_err = p.communicate()
err = "".join(lines) + rest_err
c.check(first in CASES, f"interrupt: the first case finished ({first})")
c.check(p.returncode == 130 and "interrupted: stopped 1 running case(s)" in err,
        f"interrupt: sweep exits 130 and says it stopped the running case (got {p.returncode})")
time.sleep(0.5)
c.check(not lmp_in(out2), f"interrupt: no LAMMPS process left ({lmp_in(out2)})")
c.check(finished(out2) == [first] and len(started) == 2, f"interrupt: only {first} finished, one case cut short")
if p.returncode != 130:
    print(err[-3000:])
kept = logs(out2)[first]
rc, out, err = sweep(out2)
c.check(rc == 0 and "1 already finished, 3 to run" in err, f"resume: exits 0, 1 finished, 3 to run ({rc})")
c.check(err.count(" finished in ") == 3 and first not in err.split("to run")[-1],
        "resume: ran exactly the 3 unfinished cases")
c.check(logs(out2)[first] == kept, "resume: the finished case was not rerun")
c.check(sorted(finished(out2)) == sorted(CASES), "resume: every case finished")
c.check(os.path.exists(os.path.join(out2, "fig9.png")), "resume: figures written")
if rc != 0:
    print(out[-3000:], err[-3000:])

# 3. Ctrl-C on a terminal: SIGINT to the whole process group, LAMMPS children included
out4 = os.path.join(work, "ctrl-c")
p = subprocess.Popen([sys.executable, SWEEP, *GRID[:-1], "2", "--outdir", out4], stdout=subprocess.PIPE,
                     stderr=subprocess.PIPE, text=True, stdin=subprocess.DEVNULL, start_new_session=True)
deadline = time.time() + 60
while time.time() < deadline and len(logs(out4)) < 2 and p.poll() is None:
    time.sleep(0.05)
os.killpg(p.pid, signal.SIGINT)
try:
    _, err = p.communicate(timeout=60)
except subprocess.TimeoutExpired:
    p.kill()
    _, err = p.communicate()
time.sleep(0.5)
c.check(p.returncode == 130 and "interrupted: stopped" in err and "FAILED" not in err,
        f"Ctrl-C (group): sweep exits 130, no case reported failed (got {p.returncode})")
c.check(not lmp_in(out4), f"Ctrl-C (group): no LAMMPS process left ({lmp_in(out4)})")
rc, out, err = sweep(out4, "--dry-run")
c.check(rc == 0 and "unfinished, rerun" in out and "FAILED" not in err,
        "Ctrl-C (group): the cut-short cases are listed as unfinished")
if p.returncode != 130:
    print(err[-3000:])

if not c.failed:
    shutil.rmtree(work, ignore_errors=True)
c.finish()
