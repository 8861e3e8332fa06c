#!/usr/bin/env python3
"""Breakage in the experiments' format (the paper's Tables 3 and 4) with the bridge model:
E and m_a/m_a0 against time at St_def = 0.013 (Table 3) and against St_def at a fixed time
(Table 4), over ten seeds each, with the number of agglomerates unbroken out of ten.

  python3 breakage.py [--St ST ...] [--table3-St 0.013] [--seeds SEED ...] [--strain 100]
                      [--rupture 0.3] [--da 0.20] [--law constant|lubrication] [--hmin 0.01]
                      [--var NAME VALUE ...]
                      [--jobs N] [--outdir DIR] [--dry-run]

Each case is the Table 2 deck with `-var binder bridges -var rupture R` (bridges between the
agglomerate's disks with the constant law, which relaxes a pair with the paper's Stokes
time, so St_def keeps its meaning; a bridge breaks when its gap exceeds R particle
diameters and re-forms on contact; doc/fix_binder_bridges.rst); --law lubrication uses the
squeeze-film law instead, with the viscosity whose Stokes drag gives the same tau; --var
passes any other deck variable (e.g. --var centripetal yes). It runs in
DIR/St<St>_da<da>_seed<seed>_bridges_rupture<R>[_law..._hmin...][_NAMEVALUE]/ through sweep.py's machinery: the same
resuming, parallel jobs, progress line and lock. The default St_def are the experiments'
seven of Table 4 (0.00089 to 0.094) and Table 3's 0.013; the default seeds are ten.

Measured per run from agg.fragments.dat (compute fragments: the connected pieces of the
bridge network): broken by the experiments' rule, the largest piece's mass below 0.9 of
the initial agglomerate's (m_a/m_a0 < 0.9); E of the largest piece. As in the paper's
tables, E and m_a/m_a0 are averaged over the unbroken agglomerates only (mean +- standard
error, or [min, max] with two, or the value with one; a dash when none is left). The
experiments' numbers are printed beside the simulation's; their times (1 to 14 minutes,
2,042 to 28,588 strain units by the paper's conversion) are far beyond the simulated
strain, so Table 3 is compared in its trend only: the simulation's rows are every tenth of
--strain. DIR/breakage.md holds the tables (also printed), DIR/breakage.png the figure
(suffixed with the law and the --var pairs when given).
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sweep  # noqa: E402  (re-executes under /usr/bin/python3 if numpy & co. are missing)
from sweep import plt  # noqa: E402

# the paper's Table 3 (St_def 0.013): minutes, E, m_a/m_a0, unbroken of 10
EXPERIMENT_TABLE3 = [(1, 1.11, 1.11, 10), (2, 1.17, 1.11, 10), (3, 1.16, 1.06, 10), (4, 1.18, 1.09, 10),
                     (5, 1.24, 0.96, 10), (6, 1.29, 1.03, 10), (7, 1.30, 1.01, 10), (8, 1.32, 0.99, 10),
                     (9, 1.36, 0.96, 9), (10, 1.33, 0.96, 7), (11, 1.35, 1.03, 7), (12, 1.41, 0.98, 6),
                     (13, 1.47, 1.00, 7), (14, 1.50, 0.99, 4), (15, None, None, 0)]
# the paper's Table 4 (5 minutes): St_def, E, m_a/m_a0, unbroken of 10
EXPERIMENT_TABLE4 = [(0.000889, 1.07, 1.22, 10), (0.001923, 1.14, 1.21, 10), (0.004174, 1.18, 1.18, 10),
                     (0.009108, 1.33, 1.14, 10), (0.019839, 1.38, 1.03, 10), (0.043087, 1.32, 0.92, 6),
                     (0.093804, None, None, 0)]
SEEDS = [20011, 31337, 777, 4242, 1009, 2718, 3141, 5555, 8080, 9973]
BROKEN_BELOW = 0.9        # the experiments' rule

# columns of agg.fragments.dat (fix ave/time: step, then the deck's values)
MASS, ELONGATION = 3, 7    # (1: strain, as sweep.at reads it)


def cases(args):
    extra = [("rupture", f"{args.rupture:g}")]
    if args.law != "constant":
        # only when asked, so that the constant law's directories keep their names
        extra += [("law", args.law), ("hmin", f"{args.hmin:g}")]
    extra += [tuple(pair) for pair in args.var or []]
    sts = sorted(set(args.St) | {args.table3_St})
    return [sweep.Case(st, args.da, seed, "bridges", extra) for st in sts for seed in args.seeds]


def state_at(rows, t):
    """(broken, E of the largest piece, its m_a/m_a0) at the fragment row nearest to t."""
    mass = sweep.at(rows, t, MASS)
    return mass < BROKEN_BELOW, sweep.at(rows, t, ELONGATION), mass


def summary(states):
    """Table cells from one state per seed: E and m_a/m_a0 over the unbroken, unbroken of N."""
    unbroken = [s for s in states if not s[0]]
    if not unbroken:
        return "—", "—", f"0 of {len(states)}"
    return (sweep.cell([s[1] for s in unbroken]), sweep.cell([s[2] for s in unbroken]),
            f"{len(unbroken)} of {len(states)}")


def fmt(value):
    return "—" if value is None else f"{value:.2f}"


def analyse(all_cases, args):
    rows = {c.name: sweep.read_shape(os.path.join(args.outdir, c.name, "agg.fragments.dat")) for c in all_cases}
    by_st = {}
    for c in all_cases:
        by_st.setdefault(c.st, []).append(rows[c.name])
    n = len(args.seeds)
    law = "constant law" if args.law == "constant" else f"lubrication law, hmin {args.hmin:g} d"
    md = [f"# Breakage in the experiments' format (bridge model, {law}, rupture gap "
          f"{args.rupture:g} d, d_a = {args.da:g}, {n} seeds, {args.strain:g} strain units)", "",
          "Broken: largest piece of the bridge network below 0.9 of the agglomerate's initial mass. "
          "E and m_a/m_a0: mean ± standard error over the unbroken runs (as the paper's tables "
          "average over the unbroken agglomerates).", ""]

    times = [args.strain * k / 10 for k in range(1, 11)]
    md += [f"## Table 3 format: St_def = {args.table3_St:g} against time", "",
           "| strain | E | m_a/m_a0 | unbroken | | experiment (min) | E | m_a/m_a0 | unbroken of 10 |",
           "|---|---|---|---|---|---|---|---|---|"]
    table3 = []
    for k, t in enumerate(times):
        states = [state_at(r, t) for r in by_st[args.table3_St]]
        table3.append(states)
        e, m, u = summary(states)
        exp = EXPERIMENT_TABLE3[k] if k < len(EXPERIMENT_TABLE3) else None
        exp_cells = (f"{exp[0]} | {fmt(exp[1])} | {fmt(exp[2])} | {exp[3]}" if exp else " | | | ")
        md.append(f"| {t:g} | {e} | {m} | {u} | | {exp_cells} |")
    for exp in EXPERIMENT_TABLE3[len(times):]:
        md.append(f"| | | | | | {exp[0]} | {fmt(exp[1])} | {fmt(exp[2])} | {exp[3]} |")
    md.append("")

    sts = sorted(by_st)
    md += [f"## Table 4 format: against St_def at strain {args.strain:g}", "",
           "| St_def | E | m_a/m_a0 | unbroken | | experiment St_def (5 min) | E | m_a/m_a0 | unbroken of 10 |",
           "|---|---|---|---|---|---|---|---|---|"]
    table4 = {}
    experiments = list(EXPERIMENT_TABLE4)
    for st in sts:
        states = [state_at(r, args.strain) for r in by_st[st]]
        table4[st] = states
        e, m, u = summary(states)
        # beside the experiment at the same St_def (within 10 %)
        near = min(experiments, key=lambda x: abs(math.log(x[0] / st))) if experiments else None
        if near and abs(math.log(near[0] / st)) < math.log(1.1):
            experiments.remove(near)
            exp_cells = f"{near[0]:g} | {fmt(near[1])} | {fmt(near[2])} | {near[3]}"
        else:
            exp_cells = " | | | "
        md.append(f"| {st:g} | {e} | {m} | {u} | | {exp_cells} |")
    md.append("")

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    unbroken3 = [sum(not s[0] for s in states) for states in table3]
    ax1.plot(times, unbroken3, "o-", label=f"simulation, St_def {args.table3_St:g} (strain)")
    ax1.set_xlabel("strain units")
    ax1.set_ylabel(f"unbroken of {n}")
    ax1.set_ylim(-0.5, max(n, 10) + 0.5)
    ax1b = ax1.twiny()
    ax1b.plot([x[0] for x in EXPERIMENT_TABLE3], [x[3] for x in EXPERIMENT_TABLE3], "s--", color="grey",
              label="experiments, St_def 0.013 (minutes, top axis)")
    ax1b.set_xlabel("minutes (experiments)")
    ax1.legend(frameon=False, fontsize=7, loc="center left")
    ax1b.legend(frameon=False, fontsize=7, loc="lower right")
    ax2.plot(sts, [sum(not s[0] for s in table4[st]) for st in sts], "o-", label=f"simulation, strain {args.strain:g}")
    ax2.plot([x[0] for x in EXPERIMENT_TABLE4], [x[3] for x in EXPERIMENT_TABLE4], "s--", color="grey",
             label="experiments, 5 minutes")
    ax2.set_xscale("log")
    ax2.set_xlabel("St_def")
    ax2.set_ylabel(f"unbroken of {n} (experiments: of 10)")
    ax2.set_ylim(-0.5, max(n, 10) + 0.5)
    ax2.legend(frameon=False, fontsize=7)
    fig.tight_layout()
    tag = ("" if args.law == "constant" else f"_{args.law}") + "".join(
        f"_{sweep.safe(k)}{sweep.safe(v)}" for k, v in args.var or [])
    png = os.path.join(args.outdir, f"breakage{tag}.png")
    fig.savefig(png, dpi=120)
    plt.close(fig)
    table = os.path.join(args.outdir, f"breakage{tag}.md")
    with open(table, "w") as fh:
        fh.write("\n".join(md) + "\n")
    print("\n".join(md))
    print(f"wrote {table} and {png}")


def parse_args(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--St", type=float, nargs="+", default=[x[0] for x in EXPERIMENT_TABLE4],
                    help="St_def of the Table 4 format (default: the experiments' seven)")
    ap.add_argument("--table3-St", type=float, default=0.013, help="St_def of the Table 3 format")
    ap.add_argument("--seeds", type=int, nargs="+", default=SEEDS, help="velocity seeds (default: ten)")
    ap.add_argument("--strain", type=float, default=100, help="strain units per run")
    ap.add_argument("--rupture", type=float, default=0.3, help="rupture gap in particle diameters")
    ap.add_argument("--da", type=float, default=0.20, help="agglomerate diameter (0.20: Table 2)")
    ap.add_argument("--law", choices=("constant", "lubrication"), default="constant",
                    help="bridge law (the deck's -var law; lubrication: viscosity from tau by Stokes' law)")
    ap.add_argument("--hmin", type=float, default=0.01, help="lubrication: smallest gap in particle diameters")
    ap.add_argument("--var", nargs=2, action="append", metavar=("NAME", "VALUE"),
                    help="another deck variable for every case, -var NAME VALUE (repeatable; part of the "
                    "case directories' and the outputs' names), e.g. --var centripetal yes")
    ap.add_argument("--jobs", type=int, default=len(os.sched_getaffinity(0)))
    ap.add_argument("--outdir", default=os.path.join(sweep.REPO, "run", "breakage"))
    ap.add_argument("--dry-run", action="store_true", help="list the cases and their state, run nothing")
    sweep.add_lammps_args(ap)
    a = ap.parse_args(argv)
    for name, value in (("--rupture", a.rupture), ("--strain", a.strain), ("--da", a.da), ("--hmin", a.hmin)):
        if not value > 0:
            raise SystemExit(f"ERROR: {name} {value:g} must be positive")
    if any(not st > 0 for st in a.St + [a.table3_St]):
        raise SystemExit("ERROR: every St_def must be positive")
    a.seeds = list(dict.fromkeys(a.seeds))
    a.outdir = os.path.abspath(a.outdir)
    a.jobs = max(1, a.jobs)
    return a


def main():
    args = parse_args()
    todo_all = cases(args)
    finished = [c for c in todo_all if sweep.is_finished(os.path.join(args.outdir, c.name), args.strain)]
    done = {c.name for c in finished}
    todo = [c for c in todo_all if c.name not in done]
    if args.dry_run:
        for c in todo_all:
            print(f"{c.name:<48} {'finished' if c.name in done else 'to run'}")
        est = [sweep.prior_cost(c, args.strain) for c in todo]
        print(f"{len(todo_all)} cases in {args.outdir}: {len(finished)} finished, {len(todo)} to run; "
              f"about {sweep.hms(sweep.makespan(est, args.jobs))} on {args.jobs} jobs (sweep.py's cost model)")
        return
    lock = sweep.take_outdir(args)    # noqa: F841 (held while the process lives)
    sweep.run_or_exit(todo, args, len(finished), len(todo_all), "tables")
    analyse(todo_all, args)


if __name__ == "__main__":
    main()
