"""Errors reach the log and the screen in batch runs (issue 11).

An error that only one rank detects ends the run with MPI_Abort, which does not flush
stdio. Run as on a cluster (-screen none -log FILE, or stdout redirected to a file), the
ERROR line must still be in the files and the exit code non-zero: for a stock LAMMPS
error (with and without the plugin loaded), and for an error the package raises on one
rank, on 2 ranks. Once the plugin is loaded, screen and log are line-buffered: a line
printed is in the files while the run goes on, also in a log opened later by `log`."""
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
from wetagg_testlib import LMP, MPIRUN, PLUGIN, PREAMBLE, Checks, require_environment  # noqa: E402

c = Checks()
require_environment()

SYSTEM = """units lj
dimension 2
atom_style sphere
comm_modify vel yes
region box block 0 10 0 10 -0.5 0.5
create_box 1 box
create_atoms 1 random 20 1234 NULL
"""

# the deck: 'set' finds the bad value atom by atom, so it is Error::one
BAD_MASS = SYSTEM + 'print "MARKER before the error"\nset type 1 mass -1.0\n'
# on 2 ranks the atoms sit in the left half only (rank 0 of a 2 x 1 grid): with atoms on
# both ranks each calls Error::one, and when rank 1 aborts first Open MPI kills rank 0
# before it writes the log (stock LAMMPS writes only rank 0's message there: seen once in
# a CI run under load); an error found on rank 1 alone cannot reach the log in any LAMMPS
BAD_MASS_RANK0 = (SYSTEM.replace("create_box 1 box", "processors 2 1 1\ncreate_box 1 box")
                  .replace("create_atoms 1 random 20 1234 NULL",
                           "region left block 0 4 0 10 -0.5 0.5\ncreate_atoms 1 random 20 1234 left"))
BAD_MASS_RANK0 += 'print "MARKER before the error"\nset type 1 mass -1.0\n'
# the package's one-rank error: only rank 0 opens the restitution file
MISSING_FILE = SYSTEM + "pair_style hard/overlap\npair_coeff * * no_such_file.restitution granular\n"


def command(nprocs, extra):
    args = [LMP, "-in", "in.test", "-var", "plugin", PLUGIN] + extra
    return ([MPIRUN, "-np", str(nprocs), "--oversubscribe"] + args) if nprocs > 1 else args


def write_deck(text):
    workdir = tempfile.mkdtemp(prefix="wetagg-batch-", dir=os.getcwd())
    with open(os.path.join(workdir, "in.test"), "w") as fh:
        fh.write(text)
    return workdir


def read(path):
    if not os.path.exists(path):
        return ""
    with open(path, errors="replace") as fh:
        return fh.read()


def batch_error(name, deck, needle, nprocs=1):
    # (1) as in a job script: no screen, log to a file
    wd = write_deck(deck)
    proc = subprocess.run(command(nprocs, ["-log", "log.batch", "-screen", "none"]), cwd=wd,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=120)
    log = read(os.path.join(wd, "log.batch"))
    ok = proc.returncode != 0 and needle in log and "ERROR" in log
    if not ok:
        print(f"--- exit {proc.returncode}; log:\n{log[-1500:]}\n--- output:\n{proc.stdout[-1500:]}")
    c.check(ok, f"{name}, {nprocs} rank(s), -screen none: exit {proc.returncode}, "
            f"log holds the ERROR line with '{needle}'")
    # (2) screen on, stdout redirected to a file (what a batch system does)
    wd = write_deck(deck)
    with open(os.path.join(wd, "stdout.txt"), "w") as out:
        rc = subprocess.run(command(nprocs, ["-log", "log.batch"]), cwd=wd, stdout=out,
                            stderr=subprocess.STDOUT, timeout=120).returncode
    text = read(os.path.join(wd, "stdout.txt"))
    ok = rc != 0 and needle in text and "LAMMPS (" in text
    if not ok:
        print(f"--- exit {rc}; stdout file:\n{text[-1500:]}")
    c.check(ok, f"{name}, {nprocs} rank(s), stdout to a file: exit {rc}, the file holds the "
            f"LAMMPS header and the ERROR line")


batch_error("stock error, plugin not loaded", BAD_MASS, "Invalid mass")
batch_error("stock error, plugin loaded", PREAMBLE + BAD_MASS, "Invalid mass")
batch_error("stock error on rank 0, plugin loaded", PREAMBLE + BAD_MASS_RANK0, "Invalid mass", nprocs=2)
batch_error("package error on rank 0", PREAMBLE + MISSING_FILE,
            "Cannot open hard/overlap restitution file no_such_file.restitution", nprocs=2)

# Line buffering, seen while the run is still going: the run waits in `shell sleep`
# after printing a marker; the marker must be in the new log and the stdout file before
# the process ends. Without line buffering both stay in stdio's buffers until exit.
LIVE = PREAMBLE + 'print "MARKER one"\nlog log.second\n' + SYSTEM + """pair_style hard/overlap
pair_coeff * * 0.5
fix 1 all nve
run 0
print "MARKER two"
shell sleep 60
"""
wd = write_deck(LIVE)
with open(os.path.join(wd, "stdout.txt"), "w") as out:
    proc = subprocess.Popen(command(1, ["-log", "log.first"]), cwd=wd, stdout=out,
                            stderr=subprocess.STDOUT)
    seen_log = seen_out = False
    deadline = time.time() + 50
    while time.time() < deadline and proc.poll() is None and not (seen_log and seen_out):
        seen_log = "MARKER two" in read(os.path.join(wd, "log.second"))
        seen_out = "MARKER two" in read(os.path.join(wd, "stdout.txt"))
        time.sleep(0.2)
    running = proc.poll() is None
    proc.kill()
    proc.wait()
c.check(running and seen_log, "line printed after a style's init is in a log opened by `log` "
        "while the run goes on")
c.check(running and seen_out, "the same line is in the redirected stdout while the run goes on")

c.finish()
