#!/usr/bin/env python3
"""Where the transition to large elongation lies, by a threshold rule: St_E, the St_def at
which the mean over the seeds of E at a strain first exceeds a threshold (default 1.1),
interpolated linearly in log St_def between the two grid points that bracket it, with a
16-84 % range from a bootstrap over the seeds (each St_def's seeds drawn with replacement).
Unlike the two-line knee fit of sweep.py, it needs no model of E(St_def) and is stable with
few seeds; it says where E reaches a given size, not where the slope changes. The bootstrap
range covers the seeds' scatter only: where E jumps between two grid points, the crossing is
known only to lie between them (the table names them), whatever the range says.

  python3 transition.py RESULTS.csv [...] [--strain 100] [--threshold 1.1]

RESULTS.csv: sweep.py's results files (doc/data/ keeps those of the studies quoted in
doc/validation.md). Prints a Markdown table, one line per model and agglomerate size."""
import argparse
import csv
import math
import os
import random


def crossing(points, threshold):
    """St_def where the mean of E first exceeds the threshold, going up in St_def, from
    points {St_def: [E per seed]} (log-linear interpolation between the bracketing grid
    points). None if no mean exceeds it; the smallest St_def if the first one already does
    (then the crossing lies at or below the grid, see below_grid)."""
    sts = sorted(points)
    means = [sum(points[s]) / len(points[s]) for s in sts]
    for k, (st, m) in enumerate(zip(sts, means)):
        if m > threshold:
            if k == 0:
                return st
            lo_st, lo_m = sts[k - 1], means[k - 1]
            frac = (threshold - lo_m) / (m - lo_m)
            return 10 ** (math.log10(lo_st) + frac * (math.log10(st) - math.log10(lo_st)))
    return None


def bootstrap(points, threshold, n=1000, seed=1):
    """16 and 84 % points of the crossing over n resamplings of each St_def's seeds (a
    resampling without a crossing counts as above the grid: infinity), and how many had none."""
    rng = random.Random(seed)
    values, none = [], 0
    for _ in range(n):
        sample = {st: [rng.choice(e) for _ in e] for st, e in points.items()}
        x = crossing(sample, threshold)
        if x is None:
            none += 1
        else:
            values.append(x)
    values = sorted(values) + [math.inf] * none
    pick = lambda q: values[min(len(values) - 1, int(q * len(values)))]  # noqa: E731
    return pick(0.16), pick(0.84), none


def bracket(points, x):
    """The grid points on either side of a crossing x, with their mean E."""
    sts = sorted(points)
    if x is None or x == sts[0]:
        return "-"
    hi = min(s for s in sts if s >= x)
    lo = max(s for s in sts if s < hi)
    mean = lambda s: sum(points[s]) / len(points[s])  # noqa: E731
    return f"{lo:g} ({mean(lo):.3f}) - {hi:g} ({mean(hi):.3f})"


def read(paths, strain):
    """{(model, d_a, d_a/d_p): {St_def: [E per seed]}} from results CSVs."""
    out = {}
    key = f"E_{strain:g}"
    for given in paths:
        # a sweep.py output directory stands for the results.csv it writes there
        path = os.path.join(given, "results.csv") if os.path.isdir(given) else given
        if not os.path.isfile(path):
            raise SystemExit(f"ERROR: no results file {path} (give sweep.py's results.csv or its output directory)")
        with open(path, newline="") as fh:
            for row in csv.DictReader(fh):
                if key not in row:
                    raise SystemExit(f"ERROR: {path} has no column {key}")
                case = (row["model"], float(row["d_a"]), float(row["d_a_over_d_p"]))
                out.setdefault(case, {}).setdefault(float(row["St_def"]), []).append(float(row[key]))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", nargs="+", help="sweep.py results CSV files, or the directories it wrote them in")
    ap.add_argument("--strain", type=float, default=100, help="strain at which E is taken")
    ap.add_argument("--threshold", type=float, default=1.1, help="E threshold (above 1)")
    a = ap.parse_args()
    if not a.threshold > 1.0:
        raise SystemExit(f"ERROR: --threshold {a.threshold:g} must be above 1 (E of a round agglomerate)")
    data = read(a.results, a.strain)
    print(f"| model | d_a/d_p | seeds | St_def where mean E({a.strain:g}) first exceeds {a.threshold:g} "
          f"| between grid points (mean E) | bootstrap 16-84 % | resamplings without a crossing |")
    print("|---|---|---|---|---|---|---|")
    for (model, da, ratio), points in sorted(data.items()):
        x = crossing(points, a.threshold)
        lo, hi, none = bootstrap(points, a.threshold)
        seeds = min(len(e) for e in points.values())
        first = min(points)
        where = ("none in the grid" if x is None else
                 f"at or below {first:g}" if x == first else f"{x:.3g}")
        rng_txt = " - ".join("above the grid" if math.isinf(v) else f"{v:.3g}" for v in (lo, hi))
        print(f"| {model} | {ratio:.2f} | {seeds} | {where} | {bracket(points, x)} | {rng_txt} | {none} |")


if __name__ == "__main__":
    main()
