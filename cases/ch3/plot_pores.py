#!/usr/bin/python3
"""Pore pressures and broken bonds around a point of one or more `fracsim run` folders, side by
side (e.g. a perforation with and without fluid.cavitation).

Usage: plot_pores.py OUT.png X0 X1 Y0 Y1 RUN_DIR[=TITLE] ...
  X0 X1 Y0 Y1  the window (m)
Discs are drawn at their final positions, grey when bonded and red when no intact bond is
left; dots are pore centroids coloured by their final pressure (MPa, a symmetric log scale,
so suction shows as well as overpressure); blue lines are broken bonds.
"""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection, PatchCollection  # noqa: E402
from matplotlib.colors import SymLogNorm  # noqa: E402
from matplotlib.patches import Circle  # noqa: E402


def panel(ax, run, title, x0, x1, y0, y1, norm):
    f = h5py.File(run + "/result.h5", "r")
    x = f["particles/x"][:] + f["particles/ux"][:]
    y = f["particles/y"][:] + f["particles/uy"][:]
    r = f["particles/r"][:]
    bi, bj, st = f["bonds/i"][:], f["bonds/j"][:], f["bonds/state"][:]
    intact = np.zeros(len(x), int)
    np.add.at(intact, bi[st == 0], 1)
    np.add.at(intact, bj[st == 0], 1)
    sel = np.where((x > x0) & (x < x1) & (y > y0) & (y < y1))[0]
    ax.add_collection(PatchCollection(
        [Circle((x[i], y[i]), r[i]) for i in sel],
        facecolor=["tab:red" if intact[i] == 0 else "0.85" for i in sel],
        edgecolor="k", lw=0.2, alpha=0.6))
    inwin = np.zeros(len(x), bool)
    inwin[sel] = True
    br = np.where((st != 0) & (inwin[bi] | inwin[bj]))[0]
    ax.add_collection(LineCollection(
        [[(x[bi[k]], y[bi[k]]), (x[bj[k]], y[bj[k]])] for k in br], colors="tab:blue", lw=0.6))
    p = f["flow/pressure"][:] / 1e6
    px, py = f["flow/x"][:], f["flow/y"][:]
    s = (px > x0) & (px < x1) & (py > y0) & (py < y1)
    sc = ax.scatter(px[s], py[s], c=p[s], s=6, cmap="coolwarm", norm=norm, zorder=3)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.set_title(f"{title}\nfinal pore pressure {p.min():.4g} to {p.max():.4g} MPa", fontsize=9)
    ax.set_xlabel("x (m)")
    return sc


def main():
    if len(sys.argv) < 7:
        sys.exit(__doc__)
    out = sys.argv[1]
    x0, x1, y0, y1 = map(float, sys.argv[2:6])
    runs = [a.split("=", 1) if "=" in a else (a, a) for a in sys.argv[6:]]
    norm = SymLogNorm(linthresh=1.0, vmin=-3000, vmax=3000)
    fig, axes = plt.subplots(1, len(runs), figsize=(5.5 * len(runs), 4.2), squeeze=False)
    for ax, (run, title) in zip(axes[0], runs):
        sc = panel(ax, run, title, x0, x1, y0, y1, norm)
    axes[0][0].set_ylabel("y (m)")
    fig.colorbar(sc, ax=axes[0].tolist(), label="pore pressure (MPa)")
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
