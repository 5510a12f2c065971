#!/usr/bin/python3
"""Figures of a fracsim run's fields, from RUN_DIR/result.h5 and RUN_DIR/summary.json:

  fields.png    pore pressure over the pores (/flow) and mean stress over the particles
                (/particles/mean_stress, tension positive; only pressure when the file has
                no mean stress, and the title says so)
  wellbore.png  each wellbore's pressure against time with the breakdown pressure of
                summary.json marked, the pump rate and each cluster's rate
  events.png    the bond-break events as a microseismic map (colour: time, size: energy,
                marker: tensile/shear) and their count against time

  fracsim/plot_fields.py RUN_DIR [-o OUT_DIR]        (OUT_DIR defaults to RUN_DIR)

A figure whose data the run does not have (no flow, no wells, no events) is left out.
"""
import argparse
import json
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.tri as mtri  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection, LineCollection  # noqa: E402
from matplotlib.colors import TwoSlopeNorm  # noqa: E402

MPA = 1e6
DPI = 90


def discs(ax, x, y, r, values, cmap, norm):
    """The particles as discs of their own radius, coloured by `values`."""
    c = EllipseCollection(2 * r, 2 * r, np.zeros_like(r), units="xy", offsets=np.c_[x, y],
                          offset_transform=ax.transData, cmap=cmap, norm=norm, linewidths=0)
    c.set_array(values)
    ax.add_collection(c)
    ax.set_xlim(x.min() - r.max(), x.max() + r.max())
    ax.set_ylim(y.min() - r.max(), y.max() + r.max())
    return c


def fracture_lines(ax, f, **kw):
    fr = f["fractures"]
    if len(fr["x0"]):
        seg = np.stack([np.c_[fr["x0"][:], fr["y0"][:]], np.c_[fr["x1"][:], fr["y1"][:]]], 1)
        ax.add_collection(LineCollection(seg, **kw))


def frame(ax, title):
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, fontsize=10)


def fields(f, out):
    p = f["particles"]
    x, y, r = p["x"][:], p["y"][:], p["r"][:]
    has_flow = "flow" in f and len(f["flow/pressure"]) > 2
    has_stress = "mean_stress" in p
    panels = int(has_flow) + int(has_stress)
    if panels == 0:
        return None
    fig, axs = plt.subplots(1, panels, figsize=(5.6 * panels, 4.8), squeeze=False)
    axs = list(axs.flat)
    if has_flow:
        ax = axs.pop(0)
        px, py, pp = f["flow/x"][:], f["flow/y"][:], f["flow/pressure"][:] / MPA
        lo, hi = np.percentile(pp, [0.5, 99.9])
        im = ax.tripcolor(mtri.Triangulation(px, py), pp, shading="gouraud", cmap="viridis",
                          vmin=lo, vmax=max(hi, lo + 1e-6))
        fracture_lines(ax, f, colors="w", linewidths=0.6)
        fig.colorbar(im, ax=ax, label="pore pressure (MPa)", shrink=0.85, extend="both")
        frame(ax, "pore pressure at the end (fractures white)")
    if has_stress:
        ax = axs.pop(0)
        s = p["mean_stress"][:] / MPA
        lo, hi = np.percentile(s, [1, 99])
        lo, hi = min(lo, -1e-3), max(hi, 1e-3)
        c = discs(ax, x, y, r, s, "RdBu_r", TwoSlopeNorm(0.0, lo, hi))
        fracture_lines(ax, f, colors="k", linewidths=0.8)
        fig.colorbar(c, ax=ax, label="mean stress (MPa, tension +)", shrink=0.85, extend="both")
        frame(ax, "mean stress over the particles")
    note = "" if has_stress else "\n(this result.h5 has no /particles/mean_stress: pressure only)"
    fig.suptitle(title(f) + note, fontsize=8)
    fig.tight_layout()
    path = os.path.join(out, "fields.png")
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def wellbore(f, summary, out):
    if "wellbore" not in f or not len(f["wellbore"]):
        return None
    breakdown = {w["name"]: w.get("breakdown_pressure_Pa") for w in summary.get("wellbores", [])}
    breakdown_time = {w["name"]: w.get("breakdown_time_s") for w in summary.get("wellbores", [])}
    fig, ax = plt.subplots(figsize=(7.5, 4.3))
    q_ax = ax.twinx()
    for name, g in f["wellbore"].items():
        t, pw, q = g["time"][:], g["pressure"][:] / MPA, g["rate"][:]
        ax.plot(t, pw, color="tab:blue", lw=1.6, label=f"{name} pressure")
        pb = breakdown.get(name)
        if pb:
            tb = breakdown_time.get(name)
            k = int(np.argmin(np.abs(t - tb))) if tb is not None else int(np.argmin(np.abs(pw - pb / MPA)))
            ax.plot(t[k], pb / MPA, "v", color="tab:red", ms=9)
            ax.axhline(pb / MPA, color="tab:red", lw=0.6, ls=":")
            ax.annotate(f"breakdown {pb / MPA:.2f} MPa (summary.json)", (t[k], pb / MPA),
                        textcoords="offset points", xytext=(8, 4), fontsize=8, color="tab:red")
        q_ax.plot(t, q * 1e3, color="0.3", lw=1, ls="--", label=f"{name} pump rate")
        for c, cg in g.get("clusters", {}).items():
            q_ax.plot(t, cg["rate"][:] * 1e3, lw=1, ls="-.", label=f"{c} rate")
    ax.set_xlabel("time since pumping started (s)")
    ax.set_ylabel("wellbore pressure (MPa)")
    q_ax.set_ylabel("rate (L/s per m thickness, dashed)")
    ax.legend(loc="upper left", fontsize=8)
    q_ax.legend(loc="lower right", fontsize=7)
    ax.set_title("wellbore pressure and rates", fontsize=10)
    fig.suptitle(title(f), fontsize=8)
    fig.tight_layout()
    path = os.path.join(out, "wellbore.png")
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def events(f, out):
    if "events" not in f or not len(f["events/time"]):
        return None
    ev = f["events"]
    t, ex, ey, en, mode = ev["time"][:], ev["x"][:], ev["y"][:], ev["energy"][:], ev["mode"][:]
    p = f["particles"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.6), gridspec_kw={"width_ratios": [1.15, 1]})
    a.scatter(p["x"][:], p["y"][:], s=0.2, c="0.85", linewidths=0)
    fracture_lines(a, f, colors="0.5", linewidths=0.6)
    e = np.maximum(en, 0)
    size = 15 + 200 * (e / e.max() if e.max() > 0 else np.zeros_like(e))
    sc = None
    for m, marker, label in ((0, "o", "tensile"), (1, "^", "shear")):
        k = mode == m
        if k.any():
            sc = a.scatter(ex[k], ey[k], s=size[k], c=t[k], marker=marker, cmap="plasma",
                           vmin=t.min(), vmax=max(t.max(), t.min() + 1e-9), edgecolors="k",
                           linewidths=0.4, label=f"{label} ({k.sum()})")
    if sc is not None:
        fig.colorbar(sc, ax=a, label="time (s)", shrink=0.85)
    a.legend(loc="upper right", fontsize=8)
    # Zoom on the events, with a margin of 15% of the block (at least 1 m).
    m = max(1.0, 0.15 * (p["x"][:].max() - p["x"][:].min()))
    a.set_xlim(max(ex.min() - m, p["x"][:].min()), min(ex.max() + m, p["x"][:].max()))
    a.set_ylim(max(ey.min() - m, p["y"][:].min()), min(ey.max() + m, p["y"][:].max()))
    frame(a, "bond breaks (size: released energy)")
    order = np.argsort(t)
    b.step(t[order], np.arange(1, len(t) + 1), where="post", color="k", label="events")
    b.set_xlabel("time since pumping started (s)")
    b.set_ylabel("cumulative events")
    if "wellbore" in f and len(f["wellbore"]):
        pa = b.twinx()
        for name, g in f["wellbore"].items():
            pa.plot(g["time"][:], g["pressure"][:] / MPA, color="tab:blue", lw=1, label=name)
        pa.set_ylabel("wellbore pressure (MPa, blue)")
    b.set_title("event count", fontsize=10)
    fig.suptitle(title(f), fontsize=8)
    fig.tight_layout()
    path = os.path.join(out, "events.png")
    fig.savefig(path, dpi=DPI)
    plt.close(fig)
    return path


def title(f):
    scene = f.attrs.get("scene", "")
    scene = scene.decode() if isinstance(scene, bytes) else scene
    return scene.splitlines()[0].lstrip("# ")[:100] if scene else ""


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("run", help="fracsim output folder (result.h5, summary.json)")
    ap.add_argument("-o", "--out", help="folder for the figures (default: RUN_DIR)")
    a = ap.parse_args()
    out = a.out or a.run
    os.makedirs(out, exist_ok=True)
    summary = {}
    if os.path.exists(os.path.join(a.run, "summary.json")):
        with open(os.path.join(a.run, "summary.json")) as s:
            summary = json.load(s)
    with h5py.File(os.path.join(a.run, "result.h5"), "r") as f:
        for path in (fields(f, out), wellbore(f, summary, out), events(f, out)):
            if path:
                print(path)


if __name__ == "__main__":
    main()
