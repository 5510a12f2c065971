#!/usr/bin/python3
"""Figures of an assim run: plot_assim.py DIR/assim.h5 OUTDIR [--cycles 0,4,9] [--cells I,J;...]

ln_k_<hyp>.png   log-permeability (ln k / mD): truth, prior mean, posterior means at cycles
fans_<hyp>.png   ensemble of each measured quantity (predicted during the updates, then the
                 forecast) against the observations (and the truth when synthetic)
                 (ES-MDA, root attribute method = esmda: the members and mean predicted at the
                 last assimilation and the prior mean over every cycle)
cells_<hyp>.png  posterior mean +- sd of ln k against cycle at chosen cells
fans_opm.png, multipliers_opm.png   for an OPM case (forward: opm): the first summary keys
                 and the ln multipliers (prior, final members, truth)
"""
import argparse
import os

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

DAY = 86400.0


def plot_opm(f, out):
    """OPM cases (root attribute forward = opm): data fans and the ln multipliers."""
    keys = f["observations"].attrs["keys"]
    keys = (keys.decode() if isinstance(keys, bytes) else keys).split(",")
    nk = len(keys)
    obs = f["observations/data"][:]
    T = obs.shape[0]
    I = len(f["cycles"])
    last = f[f"cycles/{I - 1}/predicted"][:]  # members x (K * nk)
    K = last.shape[1] // nk
    step = np.arange(1, T + 1)
    show = list(range(min(nk, 8)))  # the first keys (the case lists the injector first)
    fig, axs = plt.subplots(2, (len(show) + 1) // 2, figsize=(4 * ((len(show) + 1) // 2), 6),
                            squeeze=False)
    method = f.attrs.get("method", "esmda")
    method = method.decode() if isinstance(method, bytes) else method
    for ax, k in zip(axs.flat, show):
        if method == "enkf":  # each cycle predicted its own report steps, members in grey
            for i in range(I):
                p = f[f"cycles/{i}/predicted"][:, k::nk]
                ax.plot(step[i * K:(i + 1) * K], p.T, color="0.6", lw=0.5)
        else:
            ax.plot(step[:K], f["cycles/0/predicted"][:, k::nk].T, color="0.85", lw=0.5)
            ax.plot(step[:K], last[:, k::nk].T, color="0.5", lw=0.5)
        ax.plot(step, obs[:, k], ".", color="tab:red", ms=3, label="observed")
        ax.plot(step, f["truth/data"][:, k], color="tab:red", lw=0.8, label="truth")
        ax.plot(step, f["rerun_prior"][:, k], color="tab:olive", lw=1, label="re-run, prior mean")
        ax.plot(step, f["rerun_posterior"][:, k], color="tab:blue", lw=1.2,
                label="re-run, posterior mean")
        nas = K * (I if method == "enkf" else 1)  # assimilated report steps
        if T > nas:
            ax.axvline(nas + 0.5, ls="--", color="k", lw=0.8)
        ax.set_title(keys[k], fontsize=9)
        ax.set_xlabel("report step")
    axs.flat[0].legend(fontsize=7)
    fig.suptitle("data (deck units): each EnKF cycle's forecast members (grey)" if method == "enkf"
                 else "data (deck units): first (light) and last (grey) assimilation's members")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fans_opm.png"), dpi=110)
    plt.close(fig)
    prior = f["cycles/0/prior"][:]
    post = f[f"cycles/{I - 1}/posterior"][:]
    P = prior.shape[1]
    fig, ax = plt.subplots(figsize=(1.2 * P + 3, 3.5))
    x = np.arange(1, P + 1)
    ax.plot(x - 0.1, prior.T, "o", color="0.7", ms=3)
    ax.plot(x + 0.1, post.T, "o", color="tab:green", ms=3)
    ax.plot(x, f["truth/ln_multipliers"][:], "_", color="tab:red", ms=25, mew=2, label="truth")
    ax.set_xticks(x)
    ax.set_xlabel("layer group")
    ax.set_ylabel("ln(permeability multiplier)")
    ax.set_title(f"prior (grey) and final {'EnKF' if method == 'enkf' else 'ES-MDA'} (green) members")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "multipliers_opm.png"), dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("h5")
    ap.add_argument("out")
    ap.add_argument("--cycles", default="", help="cycles to show, e.g. 0,4,9 (0-based)")
    ap.add_argument("--cells", default="", help="cells 'I,J;I,J' (1-based) for the evolution")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    f = h5py.File(a.h5, "r")
    fwd = f.attrs.get("forward", "builtin")
    if (fwd.decode() if isinstance(fwd, bytes) else fwd) == "opm":
        plot_opm(f, a.out)
        return
    nx = ny = int(np.sqrt(f["prior_mean"].shape[0]))
    wells = f["observations"].attrs["wells"]
    wells = (wells.decode() if isinstance(wells, bytes) else wells).split(",")
    t_obs = f["observations/time"][:] / DAY
    obs = f["observations/data"][:]
    synthetic = "truth" in f
    K = len(f["cycles"])
    method = f.attrs.get("method", "enkf")
    esmda = (method.decode() if isinstance(method, bytes) else method) == "esmda"
    cyc = [int(c) for c in a.cycles.split(",")] if a.cycles else sorted({0, min(4, K - 1), K // 2, K - 1})
    for h in f["hypotheses"]:
        g = f["hypotheses"][h]
        pm = g["posterior_mean"][:]
        panels = ([("truth", f["truth/ln_k"][:])] if synthetic else []) + [("prior mean", f["prior_mean"][:])]
        panels += [(f"after cycle {c + 1}", pm[c]) for c in cyc]
        vals = np.concatenate([p[1] for p in panels])
        lo, hi = np.percentile(vals, 1), np.percentile(vals, 99)
        fig, axs = plt.subplots(1, len(panels), figsize=(3 * len(panels), 3.2))
        for ax, (title, v) in zip(np.atleast_1d(axs), panels):
            im = ax.imshow(v.reshape(ny, nx), origin="lower", vmin=lo, vmax=hi, cmap="viridis",
                           extent=(0.5, nx + 0.5, 0.5, ny + 0.5))
            ax.set_title(title, fontsize=9)
            ax.set_xticks([1, nx // 2, nx])
            ax.set_yticks([1, ny // 2, ny])
        fig.colorbar(im, ax=axs, shrink=0.8, label="ln(k / mD)")
        fig.suptitle(f"hypothesis {h}")
        fig.savefig(os.path.join(a.out, f"ln_k_{h}.png"), dpi=110)
        plt.close(fig)

        # fans: predicted members per cycle (/cycles for the first hypothesis, else the mean)
        first = h == list(f["hypotheses"])[0]
        nd = len(wells)
        fig, axs = plt.subplots(2, (nd + 1) // 2, figsize=(4 * ((nd + 1) // 2), 6), squeeze=False)
        for w in range(nd):
            ax = axs.flat[w]
            if esmda:  # records are assimilations, each with every cycle's data
                Kc = g["predicted_mean"].shape[1] // nd
                tc = t_obs[:Kc]
                if first:
                    ax.plot(tc, f[f"cycles/{K - 1}/predicted"][:, w::nd].T, color="0.7", lw=0.5)
                ax.plot(tc, g["predicted_mean"][0, w::nd], color="tab:olive", lw=1,
                        label="prior ensemble mean")
                ax.plot(tc, g["predicted_mean"][K - 1, w::nd], color="tab:green", lw=1.5,
                        label="last assimilation, mean")
            else:
                tc = np.array([f[f"cycles/{k}/time"][0] for k in range(K)]) / DAY
                if first:
                    pred = np.array([f[f"cycles/{k}/predicted"][:, w] for k in range(K)])
                    ax.plot(tc, pred, color="0.7", lw=0.5)
                ax.plot(tc, g["predicted_mean"][:, w], color="tab:green", lw=1.5,
                        label="ensemble mean")
            if "forecast" in g:
                fc = g["forecast"][:]
                F = fc.shape[1] // nd
                tf = tc[-1] + np.arange(1, F + 1) * (tc[1] - tc[0] if K > 1 else 1)
                ax.plot(tf, fc[:, w::nd].T, color="0.8", lw=0.5)
                ax.plot(tf, np.nanmean(fc[:, w::nd], axis=0), color="tab:green", lw=1.5)
                ax.axvline(tc[-1], ls="--", color="k", lw=0.8)
            ax.plot(t_obs, obs[:, w], ".", color="tab:red", ms=2, label="observed")
            if synthetic:
                ax.plot(t_obs, f["truth/data"][: len(t_obs), w], color="tab:red", lw=0.8, label="truth")
            ax.plot(t_obs, g["rerun"][:, w], color="tab:blue", lw=1, label="re-run, updated k")
            ax.set_title(wells[w], fontsize=9)
            ax.set_xlabel("day")
        axs.flat[0].legend(fontsize=7)
        fig.suptitle(f"hypothesis {h}: data (Pa or m^3/s)")
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, f"fans_{h}.png"), dpi=110)
        plt.close(fig)

        # parameter evolution at chosen cells
        if a.cells:
            cells = []
            for it in a.cells.split(";"):
                i, j = (int(x) for x in it.split(","))
                cells.append((f"({i},{j})", (i - 1) + nx * (j - 1)))
        else:
            cells = []
            if synthetic:
                op, se = f["truth/open_cells"][:], f["truth/sealed_cells"][:]
                if len(op):
                    cells += [("open a", op[len(op) // 3]), ("open b", op[2 * len(op) // 3])]
                if len(se):
                    cells += [("sealed c", se[len(se) // 2])]
            cells += [("matrix d", nx * ny // 2 + nx // 4)]
        sd = g["posterior_sd"][:]
        fig, axs = plt.subplots(1, len(cells), figsize=(3.2 * len(cells), 3), squeeze=False)
        for ax, (name, c) in zip(axs.flat, cells):
            k = np.arange(1, K + 1)
            ax.plot(k, pm[:, c], color="tab:green")
            ax.fill_between(k, pm[:, c] - sd[:, c], pm[:, c] + sd[:, c], color="tab:green", alpha=0.3)
            if synthetic:
                ax.axhline(f["truth/ln_k"][c], color="tab:red", ls="--")
            ax.set_title(f"{name} (cell {c % nx + 1},{c // nx + 1})", fontsize=9)
            ax.set_xlabel("cycle")
        axs.flat[0].set_ylabel("ln(k / mD)")
        fig.tight_layout()
        fig.savefig(os.path.join(a.out, f"cells_{h}.png"), dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    main()
