#!/usr/bin/env python3
"""E at a strain against St_def for the paper's drag and the bridge model side by side,
from finished sweep.py case directories (any number of sizes and seeds; seeds are averaged).

  python3 compare_models.py --rigid DIR [DIR ...] --bridges DIR [DIR ...] [--strain 100] [--out fig.png]

Each DIR is a sweep.py output folder; cases are recognised by their names
St<St>_da<da>_seed<seed>[_<model>] and read from their agg.shape.dat. Needs Debian's
python3-matplotlib."""
import argparse
import glob
import os
import re

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

NAME = re.compile(r"St([0-9.e-]+)_da([0-9.]+)_seed(\d+)")


def collect(dirs, strain):
    """{d_a: {St: [E at the strain, one per seed]}} over the finished cases in dirs."""
    out = {}
    for top in dirs:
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
            ax.plot(st, e, marker=marker, ls=style, color=colour[da], ms=4,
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
