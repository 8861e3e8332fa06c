#!/usr/bin/env python3
"""Figures 8 and 9 of the paper, the full study in one command: elongation E against St_def
at strains 25, 50, 75 and 100 (Fig. 8) for four agglomerate sizes (Fig. 9), over several
seeds, with error bars and an estimate of the transition St* for each size.

  python3 sweep.py [--St ST ...] [--da DA ...] [--seeds SEED ...] [--strain 100]
                   [--jobs N] [--model NAME] [--outdir DIR] [--dry-run] [--floor 1e-4]
                   [--lmp PATH] [--plugin PATH]

The default grid is the paper's study: the experiments' ten St_def = 0.002 10^(k/3),
k = 0..9, to two significant digits (0.002, 0.0043, 0.0093, 0.02, 0.043, 0.093, 0.2, 0.43,
0.93, 2) x d_a = 0.10, 0.15, 0.20, 0.25 (N = 10,000 fixed, so d_a/d_p = 10.98, 16.46,
21.91, 27.34, as in the paper) x seeds 20011, 31337, 777, 100 strain units each: 120 runs,
about 1 h 1 min of one core (the largest size takes 40 % of it), about 30 minutes on 2
cores (the issue's 108 runs without St_def 2: 19 min 38 s measured in session 18, 28 min
27 s in session 16, 31 min 33 s in session 13; the cost model below comes from session 16's
run, so its first estimate runs high until finished cases rescale it):

  python3 examples/agglomerate/sweep.py                  # output in run/sweep/

Each case is one single-rank LAMMPS run of in.agglomerate in DIR/St<St>_da<da>_seed<seed>/
(with _<model> appended when --model is given); up to --jobs (default: the number of cores)
run at once, the most expensive first. A case is finished when its log.lammps has the
deck's final "WETAGG done" line at the target strain and its agg.shape.dat reaches it;
such cases are never rerun, so the command resumes where an interrupted one stopped
(Ctrl-C stops the running LAMMPS processes; their directories are rerun from scratch next
time, as are those of failed runs). Each case runs on a copy of the deck in its directory
and records its wall and CPU time in sweep.json; a lock keeps a second sweep out of DIR.
--dry-run lists the cases, which are finished and the estimated time, and runs nothing. A progress line on stderr shows cases done, elapsed time
and time left (estimated from the finished cases' wall times, the running cases' strain and
a cost model by agglomerate size).

--model NAME passes -var binder NAME to the deck (not passed by default, so the paper's
Stokes-drag model runs) and names the case directories and outputs after it; --var NAME
VALUE (repeatable) passes any other deck variable to every case, likewise in the names
(e.g. --model bridges --var contacts yes).

Once every case of the grid is finished it writes DIR/fig8.png (E against St_def at each
strain for d_a = 0.20), DIR/fig8_sizes.png (the same for every size), DIR/fig9.png (E at the
last strain for every size, with the two-line fits), DIR/results.csv (one line per case: E and
the gyration aspect ratio at each strain, rotations, wall time) and DIR/tables.md (also printed): mean
+- standard error over the seeds of E and of the gyration aspect ratio at each strain and
St_def per size (min-max instead where fewer than 3 seeds), and St* per size and strain:
the break point of a continuous two-line fit of log(E - 1) against log St_def, with its
1-sigma range from the fit's covariance and a bootstrap over seeds. E - 1 <= --floor
(E - 1 <= 0 happens: a round agglomerate's E is at the noise level) is floored at --floor
for the fit, and counted in the table. If a case fails, no figures are written and the
command exits 1; running it again reruns the failed cases.

Needs Debian's python3-numpy, python3-scipy and python3-matplotlib; when the python3 first
on PATH lacks them, the script restarts itself under /usr/bin/python3."""
import argparse
import fcntl
import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time

try:
    import numpy as np
    import scipy.optimize
    import matplotlib
except ImportError:
    # a python3 first on PATH (pyenv, a virtualenv) often lacks Debian's packages: use the
    # system interpreter, once (the variable stops a loop if that one lacks them too)
    if os.path.exists("/usr/bin/python3") and not os.environ.get("WETAGG_SWEEP_REEXEC"):
        os.environ["WETAGG_SWEEP_REEXEC"] = "1"
        os.execv("/usr/bin/python3", ["/usr/bin/python3", os.path.abspath(sys.argv[0])] + sys.argv[1:])
    raise SystemExit("ERROR: sweep.py needs numpy, scipy and matplotlib "
                     "(apt-get install python3-numpy python3-scipy python3-matplotlib)")

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
CACHE = os.environ.get("WETAGG_CACHE", os.path.expanduser("~/.cache/wetagg"))
DECK = os.path.join(HERE, "in.agglomerate")

TIMES = (25, 50, 75, 100)                     # the strains of Figure 8
# the experiments' St_def: a factor 10^(1/3) apart from 0.002 to 2, two significant digits
PAPER_ST = [float(f"{0.002 * 10 ** (k / 3):.2g}") for k in range(10)]
SIZES = [0.10, 0.15, 0.20, 0.25]
SEEDS = [20011, 31337, 777]                   # those of doc/validation.md
FIG8_DA = 0.20                                # the Table 2 agglomerate
RESULT = "sweep.json"                         # per case: wall and CPU time, exit status
LOCK = ".sweep.lock"                          # held by the sweep running in DIR

# Cost model for the ordering and the first time estimates, before any case has finished:
# CPU seconds per strain unit on one core by d_a, measured on the development machine
# (session 16: the mean CPU time per case of a full run of the paper's study, 108 cases
# of 100 strain units on 2 jobs at once, the St_def averaged over, less the start-up; St_def
# changes it by about +-15 %, the size by a factor 4: the contact solve on the agglomerate's
# network dominates and grows steeply with its size). Runs of 10 strain units are not a
# guide: they gave 0.09 to 0.86, the start-up transient costing more at the largest size
# and less at the smallest. Interpolated in log-log between sizes, plus the start-up. Only
# ratios matter once a case of this invocation has finished (Progress.factor).
COST_PER_STRAIN = {0.10: 0.120, 0.15: 0.221, 0.20: 0.361, 0.25: 0.504}
COST_STARTUP = 0.3


# ----------------------------------------------------------------------------- cases


class Case:
    """One run of the deck: St_def, agglomerate diameter, seed, (optional) binder model and
    (optional) other deck variables as (name, value) pairs."""

    def __init__(self, st, da, seed, model=None, extra=()):
        self.st, self.da, self.seed, self.model, self.extra = st, da, seed, model, tuple(extra)
        self.prior = None    # estimated cost (prior_cost), set by run_cases

    @property
    def name(self):
        """Directory name; the model and the other variables are part of it so that
        several studies can share DIR."""
        name = f"St{self.st:g}_da{self.da:g}_seed{self.seed}"
        if self.model:
            name += f"_{safe(self.model)}"
        return name + "".join(f"_{safe(k)}{safe(v)}" for k, v in self.extra)

    def command(self, lmp, plugin, strain):
        """The LAMMPS command line (run in the case directory, one rank, on the copy of the
        deck that run_cases puts there)."""
        cmd = [lmp, "-in", "in.agglomerate", "-log", "log.lammps", "-screen", "none",
               "-var", "plugin", plugin, "-var", "St", f"{self.st:g}", "-var", "da", f"{self.da:g}",
               "-var", "seed", str(self.seed), "-var", "strain", f"{strain:g}",
               "-var", "snaps", "1000000", "-var", "out", "agg"]
        if self.model:
            # only when asked: the paper's model is the deck's default
            cmd += ["-var", "binder", self.model]
        for key, value in self.extra:
            cmd += ["-var", key, value]
        return cmd


def safe(text):
    """A string usable in a file name."""
    return re.sub(r"[^A-Za-z0-9._-]+", "_", text)


def grid(args):
    """All cases of the requested grid."""
    extra = [tuple(pair) for pair in args.var or []]
    return [Case(st, da, seed, args.model, extra) for da in args.da for st in args.St for seed in args.seeds]


def prior_cost(case, strain):
    """Estimated CPU seconds of a case on one idle core (COST_PER_STRAIN, log-log
    interpolation in d_a, extrapolated from the nearest two sizes outside the table)."""
    sizes = sorted(COST_PER_STRAIN)
    lo = max([d for d in sizes if d <= case.da] or sizes[:1])
    hi = min([d for d in sizes if d > case.da] or sizes[-1:])
    if lo == hi:    # outside the table: use the slope of the two nearest sizes
        lo, hi = (sizes[0], sizes[1]) if case.da < sizes[0] else (sizes[-2], sizes[-1])
    slope = math.log(COST_PER_STRAIN[hi] / COST_PER_STRAIN[lo]) / math.log(hi / lo)
    per_strain = COST_PER_STRAIN[lo] * (case.da / lo) ** slope
    return COST_STARTUP + per_strain * strain


def read_log(path):
    """(last strain reported by a 'WETAGG progress' line or None, the 'WETAGG done' line's
    words as a dict or None). Lines that begin with 'print' are LAMMPS echoing the deck."""
    progress, done = None, None
    try:
        with open(path, errors="replace") as fh:
            for line in fh:
                if line.startswith("WETAGG progress "):
                    words = line.split()
                    try:
                        progress = float(words[words.index("strain") + 1])
                    except (ValueError, IndexError):
                        pass
                elif line.startswith("WETAGG done "):
                    words = line.split()[2:]
                    done = dict(zip(words[0::2], words[1::2]))
    except OSError:
        pass
    return progress, done


def read_shape(path):
    """Rows of agg.shape.dat: step t E orientation rotations major aspect xcm ycm
    dissipated [gyration orientation]. A half-written last line is dropped."""
    rows = []
    with open(path) as fh:
        for line in fh:
            if line.strip() and not line.startswith("#"):
                try:
                    rows.append([float(x) for x in line.split()])
                except ValueError:
                    pass
    if rows and len(rows[-1]) != len(rows[0]):
        rows.pop()
    return np.array(rows) if rows else np.zeros((0, 10))


def is_finished(wd, strain):
    """A complete result: the deck's final line reached the target strain (it runs whole
    strain units past it) and the shape file goes at least as far (its output interval,
    every 5 steps, is below 0.5 strain units), and LAMMPS did not exit with an error
    afterwards (sweep.json; a directory without one, e.g. from a sweep killed outright,
    is judged by its log and shape file alone)."""
    _, done = read_log(os.path.join(wd, "log.lammps"))
    if not done:
        return False
    try:
        with open(os.path.join(wd, RESULT)) as fh:
            if json.load(fh).get("exit") != 0:
                return False
    except (OSError, ValueError, AttributeError):
        pass
    try:
        if float(done.get("time", "nan")) < strain * (1 - 1e-9):
            return False
        rows = read_shape(os.path.join(wd, "agg.shape.dat"))
    except (OSError, ValueError):
        return False
    return bool(len(rows) > 0 and rows[-1, 1] >= strain - 0.5)


def locked(outdir):
    """Whether a sweep holds the lock of outdir now."""
    try:
        with open(os.path.join(outdir, LOCK)) as fh:
            fcntl.flock(fh, fcntl.LOCK_SH | fcntl.LOCK_NB)
    except BlockingIOError:
        return True
    except OSError:
        pass
    return False


def recorded_wall(wd):
    """Wall time of a finished case from its sweep.json, or None."""
    try:
        with open(os.path.join(wd, RESULT)) as fh:
            return float(json.load(fh)["wall"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


# ----------------------------------------------------------------------------- progress


def hms(seconds):
    """Seconds as h:mm:ss (or m:ss)."""
    if seconds is None or not math.isfinite(seconds):
        return "?"
    s = int(round(max(seconds, 0)))
    return f"{s // 3600}:{s // 60 % 60:02d}:{s % 60:02d}" if s >= 3600 else f"{s // 60}:{s % 60:02d}"


def makespan(costs, jobs, busy=()):
    """When the last of jobs workers ends if costs are dealt out longest first, each to
    the worker free soonest; busy: the times at which the workers now busy get free."""
    ends = sorted(busy) + [0.0] * max(jobs - len(busy), 0)
    for cost in sorted(costs, reverse=True):
        ends.sort()
        ends[0] += cost
    return max(ends) if ends else 0.0


class Progress:
    """Cases done / total, elapsed, time left; on stderr, one line rewritten with \\r on a
    terminal, else one line per finished case.

    Time left: each remaining case's cost is the cost model's estimate times a factor
    learnt from this invocation (wall time over estimate, summed over the finished cases,
    or over the running ones from their strain so far while none has finished; the model's
    own seconds before that); a running case past a tenth of its strain needs what its own
    rate so far says for the rest, one before that its estimate less its elapsed time; the
    remaining cases are then dealt to the jobs longest-first, and the time left is when
    the last job ends (about the total divided by the jobs while many are left)."""

    def __init__(self, total, already, jobs, strain):
        self.total, self.already, self.jobs, self.strain = total, already, jobs, strain
        self.start = time.time()
        self.done, self.failed = 0, 0
        self.wall, self.prior = 0.0, 0.0    # sums over the cases finished in this invocation
        self.tty = sys.stderr.isatty()
        self.last_draw = 0.0

    def factor(self, running):
        """Wall seconds per estimated second, from what has run so far (None: no data)."""
        if self.prior > 0:
            return self.wall / self.prior
        num = den = 0.0
        for job in running:
            frac = job.fraction(self.strain)
            if frac > 0.02:    # the first strain unit includes the start-up: skip noise
                num += time.time() - job.start
                den += job.prior * frac
        return num / den if den > 0 else None

    def left(self, running, pending):
        """Estimated seconds until every case has finished."""
        k = self.factor(running)
        if k is None:
            k = 1.0
        ends = []
        for job in running:
            elapsed, frac = time.time() - job.start, job.fraction(self.strain)
            # a case well under way is its own best estimate; before that, the model's
            ends.append(elapsed * (1 - frac) / frac if frac > 0.1 else max(job.prior * k - elapsed, 0.0))
        return makespan([c.prior * k for c in pending], self.jobs, ends)

    def finished(self, job, ok, running, pending):
        """Account for a case that ended; print its line when not on a terminal."""
        self.done += 1
        if ok:
            self.wall += job.wall
            self.prior += job.prior
        else:
            self.failed += 1
        line = (f"[{self.already + self.done}/{self.total}] {job.case.name} "
                f"{'finished' if ok else 'FAILED'} in {hms(job.wall)}"
                f"{'' if not ok else ', E ' + job.final_E}; elapsed {hms(time.time() - self.start)}, "
                f"left ~{hms(self.left(running, pending))}")
        if self.tty:
            self.clear()
            if not ok:
                print(line, file=sys.stderr, flush=True)
        else:
            print(line, file=sys.stderr, flush=True)

    def draw(self, running, pending, force=False):
        """Redraw the single progress line (terminal only, at most once a second)."""
        if not self.tty or (not force and time.time() - self.last_draw < 1.0):
            return
        self.last_draw = time.time()
        n = self.already + self.done
        # running cases count with the strain they have reached
        frac = (n + sum(j.fraction(self.strain) for j in running)) / max(self.total, 1)
        bar = "#" * int(round(20 * frac))
        live = ", ".join(f"{j.case.name} {100 * j.fraction(self.strain):.0f}%" for j in running)
        line = (f"[{bar:<20}] {n}/{self.total} cases{f' ({self.failed} failed)' if self.failed else ''}"
                f"  elapsed {hms(time.time() - self.start)}  left ~{hms(self.left(running, pending))}"
                + (f"  running: {live}" if live else ""))
        width = shutil.get_terminal_size((120, 20)).columns - 1
        sys.stderr.write("\r" + line[:width].ljust(width))
        sys.stderr.flush()

    def clear(self):
        if self.tty:
            width = shutil.get_terminal_size((120, 20)).columns - 1
            sys.stderr.write("\r" + " " * width + "\r")
            sys.stderr.flush()


# ----------------------------------------------------------------------------- running


class Job:
    """A running LAMMPS process of one case."""

    def __init__(self, case, wd, cmd, prior):
        self.case, self.wd, self.prior = case, wd, prior
        self.start = time.time()
        self.wall, self.cpu, self.final_E = None, None, "?"
        self.out = open(os.path.join(wd, "lmp.out"), "w")    # stdout/stderr: MPI messages
        self.proc = subprocess.Popen(cmd, cwd=wd, stdin=subprocess.DEVNULL, stdout=self.out,
                                     stderr=subprocess.STDOUT, preexec_fn=die_with_parent)
        self.strain_seen, self.log_checked = 0.0, 0.0

    def fraction(self, strain):
        """Share of the target strain reached, from the log's progress lines (re-read at
        most every 2 s: the log is line-buffered, so the last complete line is current)."""
        if time.time() - self.log_checked > 2.0:
            self.log_checked = time.time()
            progress, _ = read_log(os.path.join(self.wd, "log.lammps"))
            if progress is not None:
                self.strain_seen = progress
        return min(self.strain_seen / strain, 1.0) if strain > 0 else 1.0

    def poll(self):
        """Exit code once the process has ended (CPU time taken from its rusage), else None."""
        try:
            pid, status, usage = os.wait4(self.proc.pid, os.WNOHANG)
        except ChildProcessError:    # reaped elsewhere (should not happen): no CPU time then
            pid, status, usage = self.proc.pid, None, None
        if pid == 0:
            return None
        if status is not None:
            self.proc.returncode = os.waitstatus_to_exitcode(status)    # keep Popen consistent
            self.cpu = usage.ru_utime + usage.ru_stime
        self.wall = time.time() - self.start
        self.out.close()
        return self.proc.returncode

    def stop(self):
        """Terminate the process (SIGTERM, then SIGKILL after 10 s) and reap it."""
        if self.proc.returncode is None:
            try:
                self.proc.terminate()
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
            except ProcessLookupError:
                pass
        self.out.close()


def die_with_parent():
    """In the child before exec: have the kernel send SIGTERM if the sweep itself dies
    (even by SIGKILL), so no orphaned LAMMPS keeps a core busy. Linux only."""
    try:
        import ctypes
        ctypes.CDLL("libc.so.6").prctl(1, signal.SIGTERM)    # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def interrupt(signum, frame):
    """SIGTERM handler: the same clean stop as Ctrl-C."""
    raise KeyboardInterrupt


def run_cases(todo, args, already, total):
    """Runs the cases, at most args.jobs at once, longest first. Returns the names of the
    failed ones. On Ctrl-C (or SIGTERM) stops the running processes and exits 130."""
    for case in todo:
        case.prior = prior_cost(case, args.strain)
    pending = sorted(todo, key=lambda c: c.prior, reverse=True)    # longest first
    running, failed = [], []
    progress = Progress(total, already, args.jobs, args.strain)
    # SIGTERM (a batch system, kill) takes the same way out as Ctrl-C
    signal.signal(signal.SIGTERM, interrupt)
    try:
        while pending or running:
            while pending and len(running) < args.jobs:
                case = pending.pop(0)
                wd = os.path.join(args.outdir, case.name)
                # an unfinished or failed directory is rerun from scratch
                shutil.rmtree(wd, ignore_errors=True)
                os.makedirs(wd)
                # each case runs on its own copy of the deck: LAMMPS rereads its input at
                # every 'jump SELF', so an edit of in.agglomerate during a sweep of hours
                # would otherwise change the running cases; the copy also records the deck
                shutil.copy(DECK, os.path.join(wd, "in.agglomerate"))
                running.append(Job(case, wd, case.command(args.lmp, args.plugin, args.strain), case.prior))
            for job in list(running):
                rc = job.poll()
                if rc is None:
                    continue
                if rc == -signal.SIGINT:
                    # Ctrl-C on a terminal reaches the whole process group: LAMMPS may die
                    # of it before this process sees its KeyboardInterrupt
                    raise KeyboardInterrupt
                running.remove(job)
                ok = rc == 0 and is_finished(job.wd, args.strain)
                _, done = read_log(os.path.join(job.wd, "log.lammps"))
                job.final_E = (done or {}).get("E", "?")
                with open(os.path.join(job.wd, RESULT), "w") as fh:
                    json.dump({"case": job.case.name, "exit": rc, "finished": ok, "wall": job.wall,
                               "cpu": job.cpu, "strain": args.strain, "jobs": args.jobs,
                               "command": job.case.command(args.lmp, args.plugin, args.strain)},
                              fh, indent=1)
                if not ok:
                    failed.append(job.case.name)
                progress.finished(job, ok, running, pending)
                if not ok:
                    print(f"WARNING: {job.case.name} failed (exit {rc}); see {job.wd}/log.lammps "
                          f"and lmp.out; it is rerun next time", file=sys.stderr, flush=True)
            progress.draw(running, pending)
            time.sleep(0.2)
    except KeyboardInterrupt:
        progress.clear()
        for job in running:
            job.stop()
        print(f"\ninterrupted: stopped {len(running)} running case(s) "
              f"({', '.join(j.case.name for j in running) or 'none'}); "
              f"{already + progress.done - progress.failed} finished cases are kept; "
              f"run the same command again to resume", file=sys.stderr, flush=True)
        sys.exit(130)
    finally:
        # any other way out (an error in this script) must not leave LAMMPS running either
        for job in running:
            job.stop()
    progress.draw(running, pending, force=True)
    progress.clear()
    return failed


# ----------------------------------------------------------------------------- analysis


def ratio(da, n=10000, nug=0.65):
    """d_a / d_p for the deck's particle diameter at fixed N."""
    nua = math.pi / 4
    dp = math.sqrt(4 * (nug * (1 - math.pi * da ** 2 / 4) + nua * math.pi * da ** 2 / 4) / (math.pi * n))
    return da / dp


def at(rows, t, col):
    """Column col of the shape row nearest to strain t (col 2: E, 6: gyration aspect ratio)."""
    return rows[np.argmin(np.abs(rows[:, 1] - t)), col]


def spread(values):
    """(mean, lower error, upper error, kind) over seeds: the standard error of the mean
    with 3 or more, min-max with 2 (a standard error of two values says little), none with 1."""
    v = np.asarray(values, float)
    m = v.mean()
    if len(v) >= 3:
        se = v.std(ddof=1) / math.sqrt(len(v))
        return m, se, se, "se"
    if len(v) == 2:
        return m, m - v.min(), v.max() - m, "minmax"
    return m, 0.0, 0.0, "one"


def bar_note(kinds, nseeds):
    """Legend text that says what the error bars are."""
    kinds = set(kinds)
    if kinds == {"se"}:
        return f"mean $\\pm$ standard error, {nseeds} seeds"
    if kinds == {"minmax"}:
        return "mean, bars min-max over 2 seeds"
    if kinds == {"one"}:
        return "one seed, no bars"
    return "mean; bars: standard error (3+ seeds), min-max (2)"


def cell(values):
    """Table cell: mean +- standard error, or mean [min, max] with fewer than 3 seeds."""
    m, lo, hi, kind = spread(values)
    if kind == "se":
        return f"{m:.3f} ± {lo:.3f}"
    if kind == "minmax":
        return f"{m:.3f} [{m - lo:.3f}, {m + hi:.3f}]"
    return f"{m:.3f}"


def two_lines(x, a, b1, b2, xb):
    """Continuous piecewise linear: slope b1 below the break xb, b2 above, value a at xb."""
    return a + b1 * np.minimum(x - xb, 0) + b2 * np.maximum(x - xb, 0)


def grid_fit(x, Y, breaks):
    """Best break point for each row of Y (linear least squares for each candidate break,
    all rows at once): returns the break and the residual sum of squares per row."""
    best = np.full(Y.shape[0], np.inf)
    arg = np.zeros(Y.shape[0])
    for xb in breaks:
        A = np.column_stack([np.ones_like(x), np.minimum(x - xb, 0), np.maximum(x - xb, 0)])
        coef, *_ = np.linalg.lstsq(A, Y.T, rcond=None)
        sse = ((A @ coef - Y.T) ** 2).sum(axis=0)
        better = sse < best
        best[better], arg[better] = sse[better], xb
    return arg, best


def break_sigma(x, y, p):
    """1-sigma of the break point from the covariance of the least-squares fit at p,
    s^2 (J^T J)^-1 with s^2 the residual variance (as curve_fit gives it), or None when
    the break is not determined (a singular J^T J, or no degrees of freedom left)."""
    a, b1, b2, xb = p
    below = x < xb
    J = np.column_stack([np.ones_like(x), np.minimum(x - xb, 0), np.maximum(x - xb, 0),
                         np.where(below, -b1, -b2)])
    dof = len(x) - 4
    if dof <= 0:
        return None
    s2 = ((two_lines(x, *p) - y) ** 2).sum() / dof
    try:
        var = s2 * np.linalg.inv(J.T @ J)[3, 3]
    except np.linalg.LinAlgError:
        return None
    return math.sqrt(var) if np.isfinite(var) and var >= 0 else None


def fit_knee(points, floor, nboot=300, rng=None):
    """St* as the break point of a continuous two-line fit of log10(E - 1) against
    log10 St_def over all seeds' points (points: {St_def: [E per seed]}).

    A grid search over the break (between the smallest and largest St_def) finds the global
    minimum, which curve_fit then polishes; the break's uncertainty is from the fit's
    covariance at the optimum (break_sigma); the bootstrap
    resamples the seeds at each St_def independently and repeats the grid search. Returns a
    dict (None where it cannot be determined)."""
    sts = sorted(points)
    if len(sts) < 4:
        return None    # four parameters: a break needs points on both sides of it
    x = np.concatenate([[math.log10(s)] * len(points[s]) for s in sts])
    y_raw = np.concatenate([np.asarray(points[s], float) - 1 for s in sts])
    floored = int((y_raw <= floor).sum())
    y = np.log10(np.maximum(y_raw, floor))
    lo, hi = math.log10(sts[0]), math.log10(sts[-1])
    breaks = np.linspace(lo, hi, 301)[1:-1]
    xb0 = grid_fit(x, y[None, :], breaks)[0][0]
    A = np.column_stack([np.ones_like(x), np.minimum(x - xb0, 0), np.maximum(x - xb0, 0)])
    a0, b10, b20 = np.linalg.lstsq(A, y, rcond=None)[0]
    best = [a0, b10, b20, xb0]
    try:
        p, _ = scipy.optimize.curve_fit(two_lines, x, y, p0=best,
                                        bounds=([-np.inf] * 3 + [lo], [np.inf] * 3 + [hi]))
        # the slope in xb jumps at every data point: keep the polish only if it is better
        if ((two_lines(x, *p) - y) ** 2).sum() <= ((two_lines(x, *best) - y) ** 2).sum():
            best = list(p)
    except (RuntimeError, ValueError):
        pass    # keep the grid search's break
    out = {"floored": floored, "points": len(x), "a": best[0], "b1": best[1], "b2": best[2], "xb": best[3],
           "sigma": break_sigma(x, y, best)}
    # bootstrap over seeds: each St_def draws its seeds' values with replacement
    rng = rng or np.random.default_rng(1)
    groups = [np.log10(np.maximum(np.asarray(points[s], float) - 1, floor)) for s in sts]
    if min(len(g) for g in groups) >= 2:
        Y = np.column_stack([g[rng.integers(0, len(g), (nboot, len(g)))] for g in groups])
        boot = grid_fit(x, Y, breaks)[0]
        out["boot"] = (np.percentile(boot, 16), np.percentile(boot, 84))
    out["edge"] = min(out["xb"] - lo, hi - out["xb"]) < 0.5 * (hi - lo) / (len(sts) - 1)
    return out


def analyse(cases, args):
    """Figures 8 and 9 and the tables from the finished cases of the grid."""
    suffix = f"_{safe(args.model)}" if args.model else ""
    suffix += "".join(f"_{safe(k)}{safe(v)}" for k, v in args.var or [])
    times = [t for t in TIMES if t <= args.strain] or [args.strain]
    last = times[-1]
    E, aspect = {}, {}    # (da, st, t) -> [value per seed]
    for case in cases:
        rows = read_shape(os.path.join(args.outdir, case.name, "agg.shape.dat"))
        for t in times:
            E.setdefault((case.da, case.st, t), []).append(at(rows, t, 2))
            aspect.setdefault((case.da, case.st, t), []).append(at(rows, t, 6))
    sizes, sts, nseeds = args.da, sorted(args.St), len(args.seeds)

    md = [f"# Figures 8 and 9: E against St_def ({len(cases)} runs, seeds "
          f"{', '.join(map(str, args.seeds))}, {args.strain:g} strain units"
          f"{', binder model ' + args.model if args.model else ''})", ""]
    md += ["Cells: mean ± standard error of the mean over the seeds (mean [min, max] with "
           "fewer than 3 seeds). E: the farthest pair's extent over the initial diameter; the "
           "gyration aspect ratio: the gyration tensor's largest over its smallest principal "
           "length (doc/compute_agglomerate.rst).", ""]
    for name, data in (("E", E), ("gyration aspect ratio", aspect)):
        for da in sizes:
            md += [f"## {name}, d_a = {da:g} (d_a/d_p = {ratio(da):.2f})", "",
                   "| St_def | " + " | ".join(f"t* = {t:g}" for t in times) + " |",
                   "|---|" + "---|" * len(times)]
            md += [f"| {st:g} | " + " | ".join(cell(data[(da, st, t)]) for t in times) + " |" for st in sts]
            md.append("")

    # St*: the knee, per size and strain
    fits = {}
    md += ["## St*: break point of a two-line fit of log(E - 1) against log St_def", "",
           f"Continuous piecewise linear fit in log-log with a free break point, over every "
           f"seed's point; range: 1 sigma of the break from the fit's covariance; bootstrap: "
           f"16-84 % of the break when each St_def's seeds are resampled. E - 1 <= {args.floor:g} "
           f"is floored at {args.floor:g} (column 'floored'). 'edge': the break lies within half "
           f"a grid step of the smallest or largest St_def, i.e. no knee inside the range; slopes "
           f"below and above that differ little mean no clear knee either.", "",
           "| d_a | d_a/d_p | t* | St* | 1-sigma range | bootstrap range | slope below | slope above | floored |",
           "|---|---|---|---|---|---|---|---|---|"]
    for da in sizes:
        for t in times:
            fit = fit_knee({st: E[(da, st, t)] for st in sts}, args.floor)
            fits[(da, t)] = fit
            if fit is None:
                md.append(f"| {da:g} | {ratio(da):.2f} | {t:g} | n/a (needs 4 or more St_def) | | | | | |")
                continue
            # a 1-sigma range wider than 3 decades (or none) says the fit does not locate a knee
            known = fit["sigma"] is not None and math.isfinite(fit["sigma"]) and fit["sigma"] < 3.0
            rng_txt = (f"{10 ** (fit['xb'] - fit['sigma']):.3g} - {10 ** (fit['xb'] + fit['sigma']):.3g}"
                       if known else "undetermined")
            boot_txt = f"{10 ** fit['boot'][0]:.3g} - {10 ** fit['boot'][1]:.3g}" if "boot" in fit else "n/a"
            md.append(f"| {da:g} | {ratio(da):.2f} | {t:g} | {10 ** fit['xb']:.3g}{' (edge)' if fit['edge'] else ''} "
                      f"| {rng_txt} | {boot_txt} | {fit['b1']:.2f} | {fit['b2']:.2f} "
                      f"| {fit['floored']} of {fit['points']} |")
    md.append("")
    if any(f and f["floored"] for f in fits.values()):
        md += [f"Some E - 1 were <= {args.floor:g} (E at or below 1 within the noise of a round "
               f"agglomerate) and were floored at {args.floor:g} for the fit.", ""]

    # Figure 8 (the Table 2 size) and the same for every size
    fig8_da = FIG8_DA if FIG8_DA in sizes else sizes[0]

    def fig8_panel(ax, da):
        kinds = []
        for t in times:
            s = [spread(E[(da, st, t)]) for st in sts]
            kinds += [k for *_, k in s]
            ax.errorbar(sts, [m for m, *_ in s], yerr=[[lo for _, lo, _, _ in s], [hi for _, _, hi, _ in s]],
                        fmt="o-", ms=4, capsize=2, label=f"t* = {t:g}")
        ax.set_xscale("log")
        ax.set_xlabel("St_def")
        ax.set_ylabel("E")
        ax.set_title(f"d_a/d_p = {ratio(da):.2f}", fontsize=9)
        ax.legend(frameon=False, fontsize=7, title=bar_note(kinds, nseeds), title_fontsize=7)

    fig, ax = plt.subplots(figsize=(5, 4))
    fig8_panel(ax, fig8_da)
    fig.tight_layout()
    fig8 = os.path.join(args.outdir, f"fig8{suffix}.png")
    fig.savefig(fig8, dpi=120)
    plt.close(fig)
    ncol = min(len(sizes), 2)
    nrow = math.ceil(len(sizes) / ncol)
    fig, axs = plt.subplots(nrow, ncol, figsize=(5 * ncol, 4 * nrow), squeeze=False)
    for ax, da in zip(axs.flat, sizes):
        fig8_panel(ax, da)
    for ax in list(axs.flat)[len(sizes):]:
        ax.set_visible(False)
    fig.tight_layout()
    fig8s = os.path.join(args.outdir, f"fig8_sizes{suffix}.png")
    fig.savefig(fig8s, dpi=120)
    plt.close(fig)

    # Figure 9: E at the last strain for every size, with the two-line fit and St*
    fig, ax = plt.subplots(figsize=(5, 4))
    kinds = []
    xs = np.logspace(math.log10(sts[0]), math.log10(sts[-1]), 200)
    for da in sizes:
        s = [spread(E[(da, st, last)]) for st in sts]
        kinds += [k for *_, k in s]
        line = ax.errorbar(sts, [m for m, *_ in s], yerr=[[lo for _, lo, _, _ in s], [hi for _, _, hi, _ in s]],
                           fmt="o", ms=4, capsize=2, label=f"d_a/d_p = {ratio(da):.2f}")
        fit = fits[(da, last)]
        if fit is not None:
            colour = line[0].get_color()
            ax.plot(xs, 1 + 10 ** two_lines(np.log10(xs), fit["a"], fit["b1"], fit["b2"], fit["xb"]),
                    "--", lw=0.8, color=colour)
            ax.axvline(10 ** fit["xb"], color=colour, lw=0.5, ls=":")
    ax.set_xscale("log")
    ax.set_xlabel("St_def")
    ax.set_ylabel(f"E at t* = {last:g}")
    ax.legend(frameon=False, fontsize=7, title=bar_note(kinds, nseeds) + "\ndashed: two-line fit, dotted: St*",
              title_fontsize=7)
    fig.tight_layout()
    fig9 = os.path.join(args.outdir, f"fig9{suffix}.png")
    fig.savefig(fig9, dpi=120)
    plt.close(fig)

    table = os.path.join(args.outdir, f"tables{suffix}.md")
    with open(table, "w") as fh:
        fh.write("\n".join(md) + "\n")
    results = write_results(cases, args, times, suffix)
    print("\n".join(md))
    print(f"wrote {fig8}, {fig8s}, {fig9}, {table} and {results}")


def write_results(cases, args, times, suffix):
    """DIR/results[_MODEL].csv: one line per case (E and gyration aspect ratio at each of the
    strains, rotations and wall time), small enough to keep with the documentation and to
    redraw the figures from (compare_models.py reads it) without the case directories."""
    path = os.path.join(args.outdir, f"results{suffix}.csv")
    head = (["model", "St_def", "d_a", "d_a_over_d_p", "seed"] + [f"E_{t:g}" for t in times]
            + [f"aspect_{t:g}" for t in times] + ["rotations", "wall_s"])
    with open(path, "w") as fh:
        fh.write(",".join(head) + "\n")
        for case in cases:
            wd = os.path.join(args.outdir, case.name)
            rows = read_shape(os.path.join(wd, "agg.shape.dat"))
            wall = recorded_wall(wd)
            values = ([case.model or "rigid", f"{case.st:g}", f"{case.da:g}", f"{ratio(case.da):.2f}",
                       str(case.seed)] + [f"{at(rows, t, 2):.5f}" for t in times]
                      + [f"{at(rows, t, 6):.5f}" for t in times]
                      + [f"{rows[-1, 4]:.4f}", f"{wall:.1f}" if wall is not None else ""])
            fh.write(",".join(values) + "\n")
    return path


# ----------------------------------------------------------------------------- main


def add_lammps_args(ap):
    """--lmp and --plugin, defaulting to the environment, then to tools/bootstrap.sh's builds."""
    ap.add_argument("--lmp", default=os.environ.get("WETAGG_LMP") or os.path.join(CACHE, "build-stable", "lmp"))
    ap.add_argument("--plugin", default=os.environ.get("WETAGG_PLUGIN")
                    or os.path.join(REPO, "build-stable", "wetaggplugin.so"))


def take_outdir(args):
    """Checks the LAMMPS paths, creates DIR and takes its lock (returned; held while the
    process keeps it): two sweeps on one directory would run (and wipe) the same cases."""
    for path in (args.lmp, args.plugin):
        if not os.path.exists(path):
            raise SystemExit(f"ERROR: {path} not found (run tools/bootstrap.sh first, or give --lmp/--plugin)")
    os.makedirs(args.outdir, exist_ok=True)
    lock = open(os.path.join(args.outdir, LOCK), "w")
    try:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except BlockingIOError:
        raise SystemExit(f"ERROR: another sweep is running in {args.outdir}")
    return lock


def run_or_exit(todo, args, nfinished, ncases, outputs):
    """Runs the unfinished cases; exits 1 naming the failed ones (then no 'outputs' are written)."""
    print(f"{ncases} cases in {args.outdir}: {nfinished} already finished, {len(todo)} to run "
          f"on {args.jobs} job(s)", file=sys.stderr, flush=True)
    failed = run_cases(todo, args, nfinished, ncases) if todo else []
    if failed:
        print(f"ERROR: {len(failed)} case(s) failed: {', '.join(failed)}; no {outputs} written; "
              f"run the same command again to rerun them", file=sys.stderr)
        sys.exit(1)


def parse_args(argv=None):
    """Command line; defaults are the paper's full study."""
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--St", type=float, nargs="+", default=PAPER_ST, help="St_def values (default: the paper's ten)")
    ap.add_argument("--da", type=float, nargs="+", default=SIZES, help="agglomerate diameters")
    ap.add_argument("--seeds", type=int, nargs="+", default=SEEDS, help="velocity seeds (the deck's 'seed')")
    ap.add_argument("--strain", type=float, default=100, help="strain units per run")
    ap.add_argument("--jobs", type=int, default=len(os.sched_getaffinity(0)),
                    help="LAMMPS processes at once, one rank each (default: the number of cores)")
    ap.add_argument("--model", help="binder model, passed as -var binder MODEL (see the deck's 'binder' "
                    "variable; default: not passed, the deck's default, the paper's model)")
    ap.add_argument("--var", nargs=2, action="append", metavar=("NAME", "VALUE"),
                    help="another deck variable for every case, -var NAME VALUE (repeatable; "
                    "part of the case directories' names), e.g. --var contacts yes")
    ap.add_argument("--outdir", default=os.path.join(REPO, "run", "sweep"))
    ap.add_argument("--dry-run", action="store_true", help="list the cases and their state, run nothing")
    ap.add_argument("--floor", type=float, default=1e-4, help="floor of E - 1 in the St* fit")
    add_lammps_args(ap)
    a = ap.parse_args(argv)
    # the same value twice would be one directory run twice at once
    a.St, a.da, a.seeds = (list(dict.fromkeys(v)) for v in (a.St, a.da, a.seeds))
    a.outdir = os.path.abspath(a.outdir)
    a.jobs = max(1, a.jobs)
    return a


def main():
    args = parse_args()
    cases = grid(args)
    finished = [c for c in cases if is_finished(os.path.join(args.outdir, c.name), args.strain)]
    done_names = {c.name for c in finished}
    todo = [c for c in cases if c.name not in done_names]
    est = sum(prior_cost(c, args.strain) for c in todo)    # CPU seconds

    if args.dry_run:
        if locked(args.outdir):
            print(f"a sweep is running in {args.outdir} now: cases listed as unfinished may be running")
        for c in sorted(cases, key=lambda c: -prior_cost(c, args.strain)):
            wall = recorded_wall(os.path.join(args.outdir, c.name)) if c.name in done_names else None
            state = f"finished ({hms(wall)})" if c.name in done_names else (
                "unfinished, rerun" if os.path.isdir(os.path.join(args.outdir, c.name)) else "to run")
            print(f"{c.name:<36} {state:<22} estimate {hms(prior_cost(c, args.strain))}")
        print(f"{len(cases)} cases in {args.outdir}: {len(finished)} finished, {len(todo)} to run; "
              f"estimated {hms(est)} of one idle core, about "
              f"{hms(makespan([prior_cost(c, args.strain) for c in todo], args.jobs))} on {args.jobs} jobs "
              f"(this script's cost model, measured on a 2-core development machine)")
        return

    lock = take_outdir(args)    # noqa: F841 (held while the process lives)
    run_or_exit(todo, args, len(finished), len(cases), "figures")
    analyse(cases, args)


if __name__ == "__main__":
    main()
