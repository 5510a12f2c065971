#!/usr/bin/python3
"""Plots of the chapter 6 study: per case, oil recovery factor and average reservoir
pressure vs time for model 1 (nonplanar, zigzag) and model 2 (planar equivalent).

Reads OPM's summary through the `summary` tool (opm-common). RF = FOPT / FOIP(t=0), both
from OPM's summary: the summary starts at flow's first time step, not at t = 0, and the deck
has no VAPOIL, so the oil in place at t = 0 is FOIP + FOPT at any time; it is taken at the
first step, its constancy over the run is checked (printed). flow's PRT "Originally in
place" is FOIP after the first time step (printed for comparison, not used). Writes figures/caseN.png and RESULTS.md,
which also carries out/dem/dem.md, the table of the fracsim runs the fractures came from.
"""
import os
import re
import subprocess

import matplotlib
import numpy as np
matplotlib.use("Agg")
import matplotlib.pyplot as plt

HERE = os.path.dirname(os.path.abspath(__file__))
OUT = os.path.join(HERE, "out")
FIG = os.path.join(HERE, "figures")
TABLE = {1: (100, 5, 0.5), 2: (100, 5, 0.9), 3: (100, 10, 0.5), 4: (100, 10, 0.9),
         5: (1000, 5, 0.5), 6: (1000, 5, 0.9), 7: (1000, 10, 0.5), 8: (1000, 10, 0.9)}
MODELS = (("nonplanar", "model 1: nonplanar (zigzag)"), ("planar", "model 2: planar equivalent"))
DEM = os.path.join(OUT, "dem", "dem.md")  # cases/ch6/dem.py's table of the fracsim runs


def source():
    """Where the fractures came from, for titles: the fracsim runs' version and resolution."""
    if not os.path.exists(DEM):
        return "fractures: no out/dem/dem.md"
    head = open(DEM).readline()
    m = re.search(r"--radius-scale ([^\s,]+)", head)
    return f"fracsim fractures, radii x {m.group(1) if m else '?'}"


def summary(base, keys):
    txt = subprocess.run(["summary", base] + keys, check=True, capture_output=True, text=True).stdout
    rows = [l.split() for l in txt.splitlines() if l.strip() and not l.split()[0].isalpha()]
    cols = list(zip(*[[float(v) for v in r] for r in rows]))
    return {k: list(c) for k, c in zip(keys, cols)}


def originally_in_place(prt):
    """The PRT's "Originally in place" oil total (STB). OPM takes it after its first time
    step (it equals FOIP there), i.e. after the well's first production: it is printed for
    comparison, not used."""
    with open(prt) as f:
        for line in f:
            if line.startswith(":Originally  in place"):
                return float(line.split(":")[2].split()[2])
    raise RuntimeError(f"{prt}: no field-totals table")


def load(n, model):
    run = os.path.join(OUT, f"case{n}_{model}", "eclipse", "run")
    base = os.path.join(run, f"CASE{n}_{model.upper()}")
    if not os.path.exists(base + ".UNSMRY"):
        return None
    d = summary(base, ["TIME", "FOPT", "FPR", "FOIP"])
    total = [a + b for a, b in zip(d["FOIP"], d["FOPT"])]
    oip = total[0]
    d["oil_balance"] = max(abs(t / oip - 1) for t in total)
    d["prt_vs_foip"] = originally_in_place(base + ".PRT") / oip - 1
    d["first_step"] = (d["TIME"][0], d["FOPT"][0])
    d["TIME"] = [0.0] + d["TIME"]
    d["FOPT"] = [0.0] + d["FOPT"]
    d["FPR"] = [d["FPR"][0]] + d["FPR"]
    d["RF"] = [100 * v / oip for v in d["FOPT"]]
    d["OIP"] = oip
    with open(base + ".PRT", errors="replace") as f:
        d["shut"] = bool(re.search(r"will be shut", f.read()))
    return d


def main():
    os.makedirs(FIG, exist_ok=True)
    rows = []
    for n, (k, phi, sr) in TABLE.items():
        fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
        res = {}
        for model, label in MODELS:
            d = load(n, model)
            res[model] = d
            if d is None:
                continue
            yrs = [t / 365.25 for t in d["TIME"]]
            a.semilogx(yrs[1:], d["RF"][1:], label=label)
            b.semilogx(yrs[1:], d["FPR"][1:], label=label)
        a.set(xlabel="time (years, log)", ylabel="oil recovery factor (%)")
        b.set(xlabel="time (years, log)", ylabel="average reservoir pressure FPR (psia)")
        for ax in (a, b):
            ax.grid(alpha=0.3)
            ax.legend()
        fig.suptitle(f"Case {n}: k = {k} nD, phi = {phi}%, Shmin/SHmax = {sr} ({source()})",
                     fontsize=10)
        fig.tight_layout()
        fig.savefig(os.path.join(FIG, f"case{n}.png"), dpi=90)
        plt.close(fig)
        m1, m2 = res["nonplanar"], res["planar"]
        f = lambda d: "n/a" if d is None else f"{d['RF'][-1]:.2f}"
        p = lambda d: "n/a" if d is None else f"{d['FPR'][-1]:.0f}"
        e = lambda d: "n/a" if d is None else f"{np.interp(0.25 * 365.25, d['TIME'], d['RF']):.2f}"
        shut = [m for m, d in res.items() if d is not None and d["shut"]]
        trend = ("n/a" if m1 is None or m2 is None else
                 f"n/a: {', '.join(shut)} well shut" if shut else
                 "yes" if m1["RF"][-1] < m2["RF"][-1] else "NO")
        o = lambda d: "n/a" if d is None else f"{d['OIP']:.0f}"
        rows.append(f"| {n} | {k} | {phi} | {sr} | {o(m1)} | {o(m2)} | {e(m1)} | {e(m2)} | {f(m1)} | {f(m2)} | {p(m1)} | {p(m2)} | {trend} |")
        for model in ("nonplanar", "planar"):
            d = res[model]
            if d is not None:
                print(f"case{n}_{model}: FOIP(0) {d['OIP']:.1f} STB, max |FOIP+FOPT - FOIP(0)| / FOIP(0) "
                      f"{d['oil_balance']:.1e}, PRT 'originally in place' vs FOIP(0) {d['prt_vs_foip']:+.1e} "
                      f"(FOPT at the first step, t = {d['first_step'][0]:.3f} d: {d['first_step'][1]:.0f} STB), "
                      f"well shut: {d['shut']}")
    # One overview: final RF of both models per case.
    finals = {m: [] for m, _ in MODELS}
    for n in TABLE:
        for m, _ in MODELS:
            d = load(n, m)
            finals[m].append(np.nan if d is None else d["RF"][-1])
    fig, ax = plt.subplots(figsize=(7, 3.5))
    x = np.arange(1, len(TABLE) + 1)
    for off, (m, label) in zip((-0.2, 0.2), MODELS):
        ax.bar(x + off, finals[m], width=0.4, label=label)
    ax.set(xlabel="case (Table 6.1)", ylabel="oil recovery factor after 4 years (%)", xticks=x)
    ax.set_title(f"Final recovery, {source()}, BHP 1000 psi", fontsize=9)
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(FIG, "summary.png"), dpi=90)
    plt.close(fig)
    yrs = "?"
    d = load(1, "planar")
    if d:
        yrs = f"{d['TIME'][-1] / 365.25:.1f}"
    with open(os.path.join(HERE, "RESULTS.md"), "w") as f:
        f.write(f"# Chapter 6 study: results ({source()})\n\n"
                f"Final values after {yrs} years. RF = FOPT / FOIP(t=0), both from OPM's summary "
                "(FOIP(0) = FOIP + FOPT, constant over each run; see plot.py). FPR in psia, BHP "
                "1000 psi (Table 6.3). Written by plot.py; see README.md for the set-up and caveats. Overview: figures/summary.png; per case: figures/caseN.png.\n\n"
                "| case | k (nD) | phi (%) | Shmin/SHmax | FOIP(0) model 1 (STB) | FOIP(0) model 2 (STB) | RF@3 months model 1 (%) | RF@3 months model 2 (%) | RF model 1 nonplanar (%) | RF model 2 planar (%) "
                "| FPR model 1 | FPR model 2 | final RF model 1 < model 2? |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        f.write("\n".join(rows) + "\n")
        if os.path.exists(DEM):
            f.write("\n## The fractures: fracsim's runs (cases/ch6/dem.py, out/dem/dem.md)\n\n"
                    + open(DEM).read())
        # The hand-written reading of the table (why the trend does or does not appear).
        disc = os.path.join(HERE, "discussion.md")
        if os.path.exists(disc):
            f.write("\n" + open(disc).read())
    print("\n".join(rows))


if __name__ == "__main__":
    main()
