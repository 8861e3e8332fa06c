#!/usr/bin/env python3
"""Figures of an agglomerate run: Figure 6 (a)-(c) of the paper (rotations, orientation
of the major axis, elongation E versus strain) and snapshots like Figures 3-5.

  python3 plot.py [--prefix agg] [--outdir .]

Reads PREFIX.shape.dat (written by in.agglomerate's fix ave/time) and PREFIX.snap.*.txt.
Rotations are counted clockwise (the sense in which simple shear with du_x/dy > 0 turns
the agglomerate), i.e. minus the counter-clockwise integral of omega_z dt / 2 pi."""
import argparse
import glob
import os
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_shape(path):
    """Columns: step t E orientation rotations(ccw) major aspect xcm ycm dissipated
    [gyration-axis orientation]"""
    data = np.loadtxt(path, comments="#")
    shape = {"t": data[:, 1], "E": data[:, 2], "orientation": data[:, 3], "rotations": -data[:, 4],
             "major": data[:, 5], "aspect": data[:, 6]}
    if data.shape[1] > 10:
        shape["gyration_orientation"] = data[:, 10]
    return shape


def read_snapshot(path):
    with open(path) as fh:
        lines = fh.read().splitlines()
    start = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    rows = np.array([[float(x) for x in l.split()] for l in lines[start + 1:]])
    # type, x, y, and with bridges each disk's fragment (smallest atom ID in it; 0: dry)
    return rows[:, 1], rows[:, 2], rows[:, 3], (rows[:, 4] if rows.shape[1] > 4 else None)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--prefix", default="agg")
    ap.add_argument("--outdir", default=".")
    ap.add_argument("--diameter", type=float, default=0.009127, help="particle diameter for the snapshots")
    a = ap.parse_args()

    s = read_shape(a.prefix + ".shape.dat")
    fig, ax = plt.subplots(3, 1, figsize=(6, 8), sharex=True)
    ax[0].plot(s["t"], s["rotations"], "k-")
    ax[0].set_ylabel("rotations")
    if "gyration_orientation" in s:
        ax[1].plot(s["t"], s["gyration_orientation"], ".", color="0.7", ms=2, label="gyration axis")
    ax[1].plot(s["t"], s["orientation"], "k.", ms=2, label="farthest pair")
    ax[1].legend(loc="upper right", fontsize=8, frameon=False, markerscale=3)
    ax[1].set_ylabel("orientation (deg)")
    ax[1].set_ylim(0, 180)
    ax[2].plot(s["t"], s["E"], "k-", label="E (farthest pair)")
    ax[2].plot(s["t"], s["aspect"], "k:", label="gyration aspect ratio")
    ax[2].set_ylabel("E")
    ax[2].legend(loc="upper right", fontsize=8, frameon=False)
    ax[2].set_xlabel("t* (strain)")
    for k, lab in enumerate("abc"):
        ax[k].text(0.02, 0.85, f"({lab})", transform=ax[k].transAxes)
    fig.tight_layout()
    fig6 = os.path.join(a.outdir, a.prefix + ".fig6.png")
    fig.savefig(fig6, dpi=120)

    snaps = sorted(glob.glob(a.prefix + ".snap.*.txt"), key=lambda p: int(re.findall(r"\.snap\.(\d+)\.txt", p)[0]))
    fig, axs = plt.subplots(1, len(snaps), figsize=(3.2 * len(snaps), 3.4))
    axs = np.atleast_1d(axs)
    for axis, path in zip(axs, snaps):
        typ, x, y, frag = read_snapshot(path)
        x, y = np.mod(x, 1.0), np.mod(y, 1.0)
        size = (axis.get_window_extent().width / 1.0 * a.diameter * 72 / fig.dpi) ** 2
        axis.scatter(x[typ == 1], y[typ == 1], s=size, c="0.8", linewidths=0)
        if frag is None:
            axis.scatter(x[typ == 2], y[typ == 2], s=size, c="k", linewidths=0)
        else:
            # the largest fragment black, the others in colours, chipped singles red
            wet = typ == 2
            ids, counts = np.unique(frag[wet], return_counts=True)
            order = ids[np.argsort(-counts, kind="stable")]
            palette = ["k", "tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown", "tab:olive"]
            for rank, fid in enumerate(order):
                members = wet & (frag == fid)
                colour = "tab:red" if members.sum() == 1 else palette[min(rank, len(palette) - 1)]
                axis.scatter(x[members], y[members], s=size, c=colour, linewidths=0)
        axis.set_aspect("equal")
        axis.set_xlim(0, 1)
        axis.set_ylim(0, 1)
        axis.set_xticks([])
        axis.set_yticks([])
        axis.set_title("t* = " + re.findall(r"\.snap\.(\d+)\.txt", path)[0])
    fig.tight_layout()
    snap = os.path.join(a.outdir, a.prefix + ".snapshots.png")
    fig.savefig(snap, dpi=120)
    print(f"wrote {fig6} and {snap}")
    late = s["t"] >= 10
    print(f"at strain {s['t'][-1]:.1f}: E = {s['E'][-1]:.3f} (largest {s['E'].max():.3f}), "
          f"gyration aspect ratio {s['aspect'][-1]:.3f}, clockwise rotations {s['rotations'][-1]:.2f}, "
          f"mean orientation (strain >= 10) {s['orientation'][late].mean():.1f} deg")


if __name__ == "__main__":
    main()
