#!/usr/bin/env python3
"""E at a strain against St_def for the paper's drag and the bridge model side by side,
from finished sweep.py case directories (any number of sizes and seeds; seeds are averaged).

  python3 compare_models.py --rigid SRC [SRC ...] --bridges SRC [SRC ...] [--strain 100] [--out fig.png]

Each SRC is a sweep.py output folder, whose cases are recognised by their names
St<St>_da<da>_seed<seed>[_<model>] and read from their agg.shape.dat, or a results CSV that
sweep.py wrote (DIR/results[_MODEL].csv, e.g. the ones kept in doc/data/). Points are means
over the seeds; bars are standard errors of the mean where there are 3 or more seeds, min-max
with 2. Needs Debian's python3-numpy and python3-matplotlib (restarts itself under /usr/bin/python3
when the python3 first on PATH lacks them)."""
import argparse
import csv
import glob
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sweep  # noqa: E402,F401  (re-executes under /usr/bin/python3 if numpy & co. are missing)
import numpy as np  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402  (sweep chose the Agg backend)

NAME = re.compile(r"St([0-9.e-]+)_da([0-9.]+)_seed(\d+)")


def collect_csv(path, strain, out):
    """Adds the cases of a sweep.py results CSV to out (E at the strain, column E_<strain>)."""
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    key = f"E_{strain:g}"
    if rows and key not in rows[0]:
        raise SystemExit(f"ERROR: {path} has no column {key} (its strains: "
                         f"{', '.join(k[2:] for k in rows[0] if k.startswith('E_'))})")
    for row in rows:
        out.setdefault(float(row["d_a"]), {}).setdefault(float(row["St_def"]), []).append(float(row[key]))


def collect(dirs, strain):
    """{d_a: {St: [E at the strain, one per seed]}} over the finished cases in dirs (sweep.py
    folders or results CSVs)."""
    out = {}
    for top in dirs:
        if top.endswith(".csv"):
            collect_csv(top, strain, out)
            continue
        if not os.path.isdir(top):
            raise SystemExit(f"ERROR: {top} is neither a sweep.py folder nor a results CSV")
        for case in sorted(glob.glob(os.path.join(top, "St*_da*_seed*"))):
            m = NAME.search(os.path.basename(case))
            shape = os.path.join(case, "agg.shape.dat")
            if not m or not os.path.exists(shape):
                continue
            rows = np.loadtxt(shape, comments="#", ndmin=2)
            if rows.shape[0] == 0 or rows[-1, 1] < strain:
                continue    # not finished to that strain
            e = rows[np.argmin(np.abs(rows[:, 1] - strain)), 2]
            out.setdefault(float(m.group(2)), {}).setdefault(float(m.group(1)), []).append(e)
    return out


def bars(values):
    """(lower, upper) error of the mean: standard error with 3 or more seeds, min-max with 2."""
    v = np.asarray(values, float)
    if len(v) >= 3:
        se = v.std(ddof=1) / np.sqrt(len(v))
        return se, se
    return v.mean() - v.min(), v.max() - v.mean()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rigid", nargs="+", default=[])
    ap.add_argument("--bridges", nargs="+", default=[])
    ap.add_argument("--strain", type=float, default=100)
    ap.add_argument("--dp", type=float, default=0.009127, help="particle diameter (for d_a/d_p labels)")
    ap.add_argument("--out", default="fig9_models.png")
    a = ap.parse_args()
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    models = [(collect(dirs, a.strain), model, marker, style)
              for dirs, model, marker, style in ((a.rigid, "paper's drag", "s", "--"), (a.bridges, "bridges", "o", "-"))]
    colour = {da: f"C{k}" for k, da in enumerate(sorted({da for data, *_ in models for da in data}))}
    for data, model, marker, style in models:
        for da in sorted(data):
            st = sorted(data[da])
            e = [np.mean(data[da][s]) for s in st]
            lo, hi = zip(*(bars(data[da][s]) for s in st))
            ax.errorbar(st, e, yerr=[lo, hi], marker=marker, ls=style, color=colour[da], ms=4, capsize=2,
                        label=f"{model}, d_a/d_p = {da / a.dp:.1f}")
    ax.axvline(0.02, color="0.5", lw=0.8, ls=":")
    ax.axvline(0.006, color="0.5", lw=0.8, ls="-.")
    ax.text(0.02, 0.55, " paper's St*", rotation=90, va="top", fontsize=7, transform=ax.get_xaxis_transform())
    ax.text(0.006, 0.55, " experiments", rotation=90, va="top", fontsize=7, transform=ax.get_xaxis_transform())
    ax.set_xscale("log")
    ax.set_xlabel("St_def")
    ax.set_ylabel(f"E at t* = {a.strain:g}")
    ax.legend(fontsize=7, frameon=False, loc="upper left", bbox_to_anchor=(0.3, 1.0))
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
