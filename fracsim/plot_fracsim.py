#!/usr/bin/python3
"""Figure of a fracsim run with wells: the fracture pattern over the particles, coloured by
aperture, and the wellbore pressure (with each cluster's share of the rate) against time,
breakdown marked at summary.json's breakdown pressure (the peak when there is none).

  fracsim/plot_fracsim.py RUN_DIR [RUN_DIR ...]      -> RUN_DIR/figure.png each
  fracsim/plot_fracsim.py RUN_DIR -o OUT.png         -> OUT.png
"""
import json
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402

M = 1.0  # plot in metres


def breakdown_pressures(run):
    """name -> breakdown pressure (Pa) from RUN/summary.json, when it has them."""
    try:
        with open(os.path.join(run, "summary.json")) as s:
            return {w["name"]: w["breakdown_pressure_Pa"] for w in json.load(s).get("wellbores", [])
                    if w.get("breakdown_pressure_Pa")}
    except (OSError, ValueError, KeyError):
        return {}


def figure(run, out=None):
    breakdown = breakdown_pressures(run)
    with h5py.File(f"{run}/result.h5", "r") as f:
        x, y = f["particles/x"][:] / M, f["particles/y"][:] / M
        fr = f["fractures"]
        seg = np.stack([np.stack([fr["x0"][:], fr["y0"][:]], 1),
                        np.stack([fr["x1"][:], fr["y1"][:]], 1)], 1) / M
        ap = np.maximum(fr["aperture"][:], 1e-7) * 1e3
        wells = {}
        if "wellbore" in f:
            for name, g in f["wellbore"].items():
                wells[name] = (g["time"][:], g["pressure"][:],
                               {c: g[f"clusters/{c}/rate"][:] for c in g.get("clusters", {})},
                               g["rate"][:])
        scene = f.attrs.get("scene", "")
    fig, (a, b) = plt.subplots(1, 2, figsize=(12, 5.2), gridspec_kw={"width_ratios": [1, 1.2]})
    a.scatter(x, y, s=0.3, c="0.8", linewidths=0)
    if len(seg):
        lc = LineCollection(seg, cmap="viridis", norm=LogNorm(ap.min(), max(ap.max(), ap.min() * 10)),
                            linewidths=2)
        lc.set_array(ap)
        a.add_collection(lc)
        fig.colorbar(lc, ax=a, label="aperture (mm)")
    a.set_aspect("equal")
    a.set_xlabel("x, S_hmin direction (m)")
    a.set_ylabel("y, S_Hmax direction (m)")
    a.set_title("fracture pattern")
    for name, (t, p, cl, q) in wells.items():
        b.plot(t / 60, p / 1e6, label=f"{name} pressure")
        # summary.json's breakdown pressure, at the sample nearest to it (else the peak)
        pb = breakdown.get(name)
        k = int(np.argmin(np.abs(p - pb))) if pb else int(np.argmax(p))
        pb = pb or p[k]
        b.plot(t[k] / 60, pb / 1e6, "rv")
        b.annotate(f"breakdown {pb / 1e6:.1f} MPa", (t[k] / 60, pb / 1e6),
                   textcoords="offset points", xytext=(5, 5), fontsize=8)
        if cl:
            c2 = b.twinx()
            for c, r in cl.items():
                share = np.where(q > 0, r / np.where(q > 0, q, 1), 0)
                c2.plot(t / 60, share, lw=0.8, ls="--", label=c)
            c2.set_ylabel("share of the pump rate (dashed)")
            c2.set_ylim(-0.05, 1.05)
            c2.legend(loc="lower right", fontsize=7)
    b.set_xlabel("time (min)")
    b.set_ylabel("wellbore pressure (MPa)")
    b.legend(loc="upper left", fontsize=8)
    b.set_title("wellbore pressure")
    first = scene.splitlines()[0] if scene else run
    fig.suptitle(first.lstrip("# ")[:110], fontsize=9)
    fig.tight_layout()
    out = out or f"{run}/figure.png"
    fig.savefig(out, dpi=110)
    plt.close(fig)
    print(out)


if __name__ == "__main__":
    args = sys.argv[1:]
    if not args:
        sys.exit(__doc__)
    if "-o" in args:
        k = args.index("-o")
        if k + 1 >= len(args) or len(args) != 3:
            sys.exit("usage: plot_fracsim.py RUN_DIR -o OUT.png")
        out = args[k + 1]
        rest = args[:k] + args[k + 2:]
        figure(rest[0], out)
    else:
        for r in args:
            figure(r)
