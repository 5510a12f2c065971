#!/usr/bin/python3
"""Toughness-dominated KGD over several packings (docs/verification.md, issue 3).

Usage: kgd_seeds.py OUT [--seeds 3,4,5,6,7] [--jobs 2] [--kic 10.82e6 | --growth] [--scene F]
                     [--fracsim BIN]

Runs `fracsim run` on cases/verification/kgd.yaml with each seed (OUT/seed<N>/; a finished
run is not redone), then compares each run and the mean over the runs with
a(V) = (E' V^2 / (4 pi G_c))^(1/3), p(V) = (2 E' G_c^2 / (pi V))^(1/3), G_c = K_Ic^2 / E'.
Half-length: half the x-extent of the notch and the broken bonds (as verification_kgd_slow);
p: the source pore's pressure. The window is 2 a0 <= a_exact(V) <= W/8, sampled at 40 volumes
(each run's state at a volume: its last accepted step at or before it). Also prints
K_eff = p sqrt(pi a) at the steps where bonds broke (the lattice's growth resistance).
Writes OUT/kgd_seeds.csv (one row per run and volume) and prints the tables.

--growth: K_Ic is the growth toughness K_R instead, measured first by the dry growth test
(cases/verification/kgd_growth.yaml, OUT/growth<N>/, same seeds and so the same packings):
K = 2 p sqrt(a / pi) asin(a0 / a) at each advance, pooled over the advances in the window
(2 a0 <= a < W/8), as tests/fracsim/verification_kgd_slow.cpp does (which uses seeds 3-12:
pass --seeds 3,4,5,6,7,8,9,10,11,12 for its K_R; the default five give another).
"""
import argparse
import concurrent.futures as cf
import json
import os
import re
import subprocess
import sys

import h5py
import numpy as np
import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def qty(v):
    return float(str(v).split()[0])


def formulas(Ep, kic):
    """Volume-controlled toughness KGD: a(V) and p(V) for E' and K_Ic (G_c = K_Ic^2 / E')."""
    Gc = kic**2 / Ep
    return (lambda V: np.cbrt(Ep * V * V / (4 * np.pi * Gc)),
            lambda V: np.cbrt(2 * Ep * Gc * Gc / (np.pi * V)))


def run(fracsim, scene_text, seed, out, prefix="seed", who="kgd_seeds"):
    """`fracsim run` of scene_text with `seed` into OUT/<prefix><seed>/ (kept if finished)."""
    d = os.path.join(out, f"{prefix}{seed}")
    if os.path.exists(os.path.join(d, "summary.json")):
        return d
    os.makedirs(d, exist_ok=True)
    scene = os.path.join(d, "scene.yaml")
    with open(scene, "w") as f:
        f.write(re.sub(r"(?m)^seed: [0-9]+", f"seed: {seed}", scene_text))
    log = os.path.join(d, "log.txt")
    with open(log, "w") as lf:
        rc = subprocess.call([fracsim, "run", scene, "--out", d, "--quiet"], stdout=lf, stderr=lf)
    if rc != 0:
        sys.exit(f"{who}: {prefix} {seed} failed (exit {rc}); its log: {log}")
    return d


def growth(fracsim, seed, out):
    """(a before, K) at each advance of the dry growth test (kgd_growth.yaml) with `seed`."""
    text = open(os.path.join(HERE, "kgd_growth.yaml")).read()
    sc = yaml.safe_load(text)
    a0 = qty(sc["cracks"][0]["length"]) / 2
    xc = qty(sc["cracks"][0]["center"][0])
    value, unit = str(sc["cracks"][0]["pressure"]).split()
    pmax = float(value) * {"Pa": 1.0, "kPa": 1e3, "MPa": 1e6, "GPa": 1e9}[unit]
    d = run(fracsim, text, seed, out, prefix="growth")
    f = h5py.File(os.path.join(d, "result.h5"), "r")
    t = f["events/time"][:]
    x = f["events/x"][:]
    order = np.argsort(t, kind="stable")
    t, x = t[order], x[order]
    lo, hi, out_ = xc - a0, xc + a0, []
    for tk in np.unique(t):
        a = 0.5 * (hi - lo)
        out_.append((a, 2 * pmax * tk * np.sqrt(a / np.pi) * np.arcsin(min(1.0, a0 / a))))
        lo, hi = min(lo, x[t == tk].min()), max(hi, x[t == tk].max())
    return np.array(out_).reshape(-1, 2)


def state(d, a0, xc):
    """(V, a, p, broke) per accepted step of one run."""
    s = json.load(open(os.path.join(d, "summary.json")))
    f = h5py.File(os.path.join(d, "result.h5"), "r")
    g = f["wellbore"][list(f["wellbore"].keys())[0]]
    t = g["time"][:]
    p = g["pressure"][:]
    et = f["events/time"][:]
    ex = f["events/x"][:]
    order = np.argsort(et)
    et, ex = et[order], ex[order]
    lo = np.minimum.accumulate(np.minimum(ex, xc - a0)) if len(ex) else ex
    hi = np.maximum.accumulate(np.maximum(ex, xc + a0)) if len(ex) else ex
    a = np.empty_like(t)
    nb = np.empty(len(t), dtype=int)
    for k, tk in enumerate(t):
        n = int(np.searchsorted(et, tk * (1 + 1e-12), side="right"))
        nb[k] = n
        a[k] = a0 if n == 0 else 0.5 * (hi[n - 1] - lo[n - 1])
    broke = np.diff(np.concatenate([[0], nb])) > 0
    return s, t, a, p, broke


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--seeds", default="3,4,5,6,7")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--kic", type=float, default=10.82e6,
                    help="K_Ic in Pa m^0.5 (the notch test's mean, docs/verification.md)")
    ap.add_argument("--growth", action="store_true",
                    help="use the growth toughness of the dry growth test (kgd_growth.yaml)")
    ap.add_argument("--scene", default=os.path.join(HERE, "kgd.yaml"))
    ap.add_argument("--fracsim", default=os.path.join(ROOT, "build/fracsim/fracsim"))
    o = ap.parse_args()
    seeds = [int(x) for x in o.seeds.split(",")]
    text = open(o.scene).read()
    sc = yaml.safe_load(text)
    a0 = qty(sc["cracks"][0]["length"]) / 2
    xc = qty(sc["cracks"][0]["center"][0])
    W = qty(sc["domain"]["width"])
    Q0 = qty(sc["injection"][0]["rate"]) / qty(sc["domain"].get("thickness", "1 m"))
    os.makedirs(o.out, exist_ok=True)
    with cf.ThreadPoolExecutor(o.jobs) as ex:
        dirs = list(ex.map(lambda sd: run(o.fracsim, text, sd, o.out), seeds))
    runs = [state(d, a0, xc) for d in dirs]
    if o.growth:
        with cf.ThreadPoolExecutor(o.jobs) as ex:
            adv = list(ex.map(lambda sd: growth(o.fracsim, sd, o.out), seeds))
        pooled = np.concatenate([g[(g[:, 0] >= 2 * a0) & (g[:, 0] < W / 8), 1] for g in adv])
        if len(pooled) == 0:
            sys.exit("kgd_seeds: the growth tests made no advance in the window")
        o.kic = pooled.mean()
        print(f"growth toughness K_R {o.kic / 1e6:.4g} MPa m^0.5 (sd {pooled.std() / 1e6:.3g}) "
              f"over {len(pooled)} advances with {2 * a0:g} <= a < {W / 8:g} m, seeds {o.seeds}")
    Ep = np.mean([r[0]["elastic"]["plane_strain_modulus_Pa"] for r in runs])
    Gc = o.kic**2 / Ep
    a_th, p_th = formulas(Ep, o.kic)
    # the window in V: 2 a0 <= a_th(V) <= W/8
    V_lo = np.sqrt(4 * np.pi * Gc * (2 * a0) ** 3 / Ep)
    V_hi = np.sqrt(4 * np.pi * Gc * (W / 8) ** 3 / Ep)
    V_end = min(Q0 * r[1][-1] for r in runs)
    V_hi = min(V_hi, V_end)
    if not V_lo < V_hi:
        sys.exit("kgd_seeds: a run ended before the window (2 a0 <= a_exact <= W/8)")
    Vs = np.geomspace(V_lo, V_hi, 40)
    print(f"E' {Ep / 1e9:.4g} GPa (mean of the runs), K_Ic {o.kic / 1e6:.4g} MPa m^0.5, "
          f"window V {V_lo:.4g}-{V_hi:.4g} m^2 (a_exact {a_th(V_lo):.3f}-{a_th(V_hi):.3f} m)")
    A = np.empty((len(runs), len(Vs)))
    P = np.empty_like(A)
    rows = []
    print("| seed | breaks | steps | a error mean / worst | p error mean / worst | "
          "K_eff at breaks mean (min-max) MPa m^0.5 | wall s |")
    print("|---|---|---|---|---|---|---|")
    for i, (seed, (s, t, a, p, broke)) in enumerate(zip(seeds, runs)):
        V = Q0 * t
        k = np.searchsorted(V, Vs * (1 + 1e-12), side="right") - 1
        if (k < 0).any():
            sys.exit(f"kgd_seeds: seed {seed} has no step before the window's first volume")
        A[i] = a[k]
        P[i] = p[k]
        ea = A[i] / a_th(Vs) - 1
        ep = P[i] / p_th(Vs) - 1
        inw = (a_th(V) >= 2 * a0) & (a_th(V) <= W / 8)
        keff = (p * np.sqrt(np.pi * a))[broke & inw]
        for Vj, aj, pj in zip(Vs, A[i], P[i]):
            rows.append((seed, Vj, aj, pj, a_th(Vj), p_th(Vj)))
        print(f"| {seed} | {s['broken_bonds']} | {s['flow_steps']} | {100 * ea.mean():+.1f}% / "
              f"{100 * np.abs(ea).max():.1f}% | {100 * ep.mean():+.1f}% / "
              f"{100 * np.abs(ep).max():.1f}% | "
              + (f"{keff.mean() / 1e6:.2f} ({keff.min() / 1e6:.2f}-{keff.max() / 1e6:.2f})"
                 if len(keff) else "-")
              + f" | {s['timing_s']['total']:.0f} |")
    ma, mp = A.mean(0), P.mean(0)
    ea = ma / a_th(Vs) - 1
    ep = mp / p_th(Vs) - 1
    print(f"mean over {len(runs)} packings: a error mean {100 * ea.mean():+.1f}% worst "
          f"{100 * np.abs(ea).max():.1f}%, p error mean {100 * ep.mean():+.1f}% worst "
          f"{100 * np.abs(ep).max():.1f}%")
    print("V m^2, mean a m (exact, error), mean p MPa (exact, error):")
    for j in range(0, len(Vs), 4):
        print(f"  {Vs[j]:.4e}  {ma[j]:.3f} ({a_th(Vs[j]):.3f}, {100 * ea[j]:+.1f}%)  "
              f"{mp[j] / 1e6:.3f} ({p_th(Vs[j]) / 1e6:.3f}, {100 * ep[j]:+.1f}%)")
    with open(os.path.join(o.out, "kgd_seeds.csv"), "w") as f:
        f.write("seed,V_m2,a_m,p_Pa,a_exact_m,p_exact_Pa\n")
        for r in rows:
            f.write(",".join(f"{x:.6g}" for x in r) + "\n")


if __name__ == "__main__":
    main()
