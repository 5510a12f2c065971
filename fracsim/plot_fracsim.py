#!/usr/bin/python3
"""Figure of a fracsim run with wells: the fracture pattern over the particles, coloured by
aperture, and the wellbore pressure (with each cluster's share of the rate) against time,
steps whose flow-mechanics coupling ended unconverged circled, each cluster's own pressure
dotted when the rate is split equally (they then differ),
breakdown marked where summary.json puts it.

  fracsim/plot_fracsim.py RUN_DIR [RUN_DIR ...]      -> RUN_DIR/figure.png each
  fracsim/plot_fracsim.py RUN_DIR -o OUT.png         -> OUT.png
"""
import json
import os
import sys
import textwrap

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402

M = 1.0  # plot in metres


def read_summary(run):
    """RUN/summary.json as a dict ({} when it is missing or unreadable)."""
    try:
        with open(os.path.join(run, "summary.json")) as s:
            return json.load(s)
    except (OSError, ValueError):
        return {}


def breakdown_pressures(summary):
    """well name -> (breakdown pressure Pa, its time s or None), for the wells whose summary
    gives one."""
    return {w["name"]: (w["breakdown_pressure_Pa"], w.get("breakdown_time_s"))
            for w in summary.get("wellbores", []) if w.get("breakdown_pressure_Pa")}


def first_peak(p, drop=0.05):
    """Index of the breakdown by fracsim's rule (find_breakdown): the first peak the pressure
    falls from by `drop`, else the largest. For summaries written before breakdown_time_s,
    whose breakdown_pressure_Pa was the series' largest pressure."""
    k = 0
    for i in range(len(p)):
        k = i if p[i] > p[k] else k
        if p[i] < (1 - drop) * p[k]:
            break
    return k


def status_line(summary):
    """How the run ended: time reached, breaks, and why it stopped (from summary.json)."""
    if not summary:
        return ""
    text = f"t = {summary.get('end_time_s', 0):.4g} s, {summary.get('broken_bonds', 0)} breaks"
    stop = summary.get("stop_reason", "")
    if stop and stop != "end of the scene's time":
        text += "; ended: " + stop
    return text if len(text) <= 140 else text[:139] + "\u2026"


def figure(run, out=None):
    summary = read_summary(run)
    breakdown = breakdown_pressures(summary)
    with h5py.File(f"{run}/result.h5", "r") as f:
        x, y = f["particles/x"][:] / M, f["particles/y"][:] / M
        fr = f["fractures"]
        seg = np.stack([np.stack([fr["x0"][:], fr["y0"][:]], 1),
                        np.stack([fr["x1"][:], fr["y1"][:]], 1)], 1) / M
        ap = np.maximum(fr["aperture"][:], 1e-7) * 1e3
        wells, unconverged, cluster_pressure = {}, {}, {}
        if "wellbore" in f:
            for name, g in f["wellbore"].items():
                wells[name] = (g["time"][:], g["pressure"][:],
                               {c: g[f"clusters/{c}/rate"][:] for c in g.get("clusters", {})},
                               g["rate"][:])
                # steps whose coupling ended unconverged, and (rate_split: equal) each
                # cluster's own pressure; files written before these existed have neither
                if "unconverged_rounds" in g:
                    unconverged[name] = g["unconverged_rounds"][:] > 0
                cp = {c: g[f"clusters/{c}/pressure"][:] for c in g.get("clusters", {})
                      if "pressure" in g[f"clusters/{c}"]}
                if cp and any(np.max(np.abs(v - g["pressure"][:])) > 1e-6 * np.max(np.abs(v))
                              for v in cp.values()):
                    cluster_pressure[name] = cp
        scene = f.attrs.get("scene", "")
    has_clusters = any(cl for (_, _, cl, _) in wells.values())
    fig = plt.figure(figsize=(12, 5.6))
    grid = fig.add_gridspec(2 if has_clusters else 1, 2, width_ratios=[1, 1.2],
                            height_ratios=[1.6, 1] if has_clusters else [1])
    a = fig.add_subplot(grid[:, 0])
    b = fig.add_subplot(grid[0, 1])
    a.scatter(x, y, s=0.3, c="0.8", linewidths=0)
    if len(seg):
        lc = LineCollection(seg, cmap="viridis", norm=LogNorm(ap.min(), max(ap.max(), ap.min() * 10)),
                            linewidths=2)
        lc.set_array(ap)
        a.add_collection(lc)
        fig.colorbar(lc, ax=a, label="aperture (mm)")
    # the perforations the fractures start from, numbered as the clusters are
    for k, fracture in enumerate(summary.get("fractures", [])):
        sx, sy = fracture.get("source_m", (None, None))
        if sx is None:
            continue
        a.plot(sx / M, sy / M, "r^", ms=5)
        a.annotate(str(fracture.get("perforation", k)).split(".")[-1].replace("cluster", "c"),
                   (sx / M, sy / M), textcoords="offset points", xytext=(2, -9), fontsize=6,
                   color="r")
    a.set_aspect("equal")
    a.set_xlabel("x, S_hmin direction (m)")
    a.set_ylabel("y, S_Hmax direction (m)")
    a.set_title("fracture pattern (red: perforations)")
    c2 = fig.add_subplot(grid[1, 1], sharex=b) if has_clusters else None
    for name, (t, p, cl, q) in wells.items():
        line, = b.plot(t / 60, p / 1e6, label=f"{name} pressure")
        for c, pc in cluster_pressure.get(name, {}).items():
            b.plot(t / 60, pc / 1e6, lw=0.7, ls=":", label=c.replace("cluster", "c"))
        bad = unconverged.get(name)
        if bad is not None and bad.any():
            b.plot(t[bad] / 60, p[bad] / 1e6, "o", mfc="none", mec="0.4", ms=5,
                   label=f"coupling unconverged ({bad.sum()} of {len(bad)} steps)")
        # summary.json's breakdown at its time (older summaries: fracsim's rule on the series)
        pb, tb = breakdown.get(name, (None, None))
        k = int(np.argmin(np.abs(t - tb))) if pb and tb is not None else first_peak(p)
        pb = p[k] if tb is None else pb
        b.plot(t[k] / 60, pb / 1e6, "v", color=line.get_color(), ms=7,
               label=f"{name} breakdown {pb / 1e6:.1f} MPa")
        for c, r in cl.items():
            share = np.where(q > 0, r / np.where(q > 0, q, 1), 0)
            c2.plot(t / 60, share, lw=0.8, label=c.replace("cluster", "c"))
    b.set_ylabel("wellbore pressure (MPa)")
    b.legend(loc="lower right", fontsize=7)
    b.set_title("wellbore pressure")
    if c2 is not None:
        c2.set_ylabel("share of the pump rate")
        c2.set_ylim(-0.05, 1.05)
        c2.legend(loc="center right", fontsize=6, ncol=2)
        c2.set_xlabel("time (min)")
        plt.setp(b.get_xticklabels(), visible=False)
    else:
        b.set_xlabel("time (min)")
    first = scene.splitlines()[0] if scene else run
    title = textwrap.wrap(first.lstrip("# "), 120)[:2] + [status_line(summary)]
    fig.suptitle("\n".join(t for t in title if t), fontsize=9)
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
