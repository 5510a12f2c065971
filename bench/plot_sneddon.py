#!/usr/bin/python3
"""Plot bench_sneddon's CSV: error vs wall time and vs a/d.

w_max is the amplitude w0 of the least-squares fit w0 sqrt(1 - s^2/a^2) over all cut bonds.
The right panel adds the least-squares power law of the profile L2 error over a/d >= 10
(both seeds), whose exponent is the observed order of convergence.

Usage: /usr/bin/python3 bench/plot_sneddon.py sneddon.csv docs/figures/sneddon_accuracy_cost.png
(Debian's python3 has matplotlib; the pyenv python3 on PATH may not.)
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else "sneddon.csv"
    dst = sys.argv[2] if len(sys.argv) > 2 else "sneddon_accuracy_cost.png"
    rows = list(csv.DictReader(open(src)))
    seeds = sorted({r["seed"] for r in rows})
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    markers = ["o", "s", "^", "D"]
    for k, seed in enumerate(seeds):
        rs = sorted((r for r in rows if r["seed"] == seed), key=lambda r: float(r["a_over_d"]))
        ad = [float(r["a_over_d"]) for r in rs]
        t = [float(r["total_s"]) for r in rs]
        em = [max(float(r["max_opening_error"]), 1e-5) for r in rs]
        l2 = [max(float(r["profile_l2"]), 1e-5) for r in rs]
        bad = [float(r["final_residual"]) > 1e-8 for r in rs]
        mk = markers[k % len(markers)]
        ax[0].loglog(t, em, mk + "-", color="C0", label=f"|w0/(4pa/E') - 1|, seed {seed}")
        ax[0].loglog(t, l2, mk + "--", color="C1", label=f"profile L2, seed {seed}")
        ax[1].loglog(ad, em, mk + "-", color="C0", label=f"|w0/(4pa/E') - 1|, seed {seed}")
        ax[1].loglog(ad, l2, mk + "--", color="C1", label=f"profile L2, seed {seed}")
        for x, y, b in zip(t, em, bad):
            if b:
                ax[0].plot(x, y, "x", color="red", ms=12)
        for x, y, b in zip(ad, em, bad):
            if b:
                ax[1].plot(x, y, "x", color="red", ms=12)
        for r, x, y in zip(rs, t, l2):
            ax[0].annotate(r["particles"], (x, y), fontsize=7, xytext=(3, -9),
                           textcoords="offset points")
    # Observed order of the profile L2 error: power-law fit over a/d >= 10, all seeds.
    pts = [(math.log(float(r["a_over_d"])), math.log(float(r["profile_l2"])))
           for r in rows if float(r["a_over_d"]) >= 10 and float(r["profile_l2"]) > 0]
    if len(pts) >= 3:
        n = len(pts)
        mx = sum(p[0] for p in pts) / n
        my = sum(p[1] for p in pts) / n
        slope = sum((p[0] - mx) * (p[1] - my) for p in pts) / sum((p[0] - mx) ** 2 for p in pts)
        xs = [min(math.exp(p[0]) for p in pts), max(math.exp(p[0]) for p in pts)]
        ys = [math.exp(my + slope * (math.log(x) - mx)) for x in xs]
        ax[1].loglog(xs, ys, ":", color="k", label=f"L2 fit (a/d >= 10): order {-slope:.2f}")
        print(f"profile L2 observed order over a/d >= 10: {-slope:.2f}")
    ax[0].set_xlabel("wall time of simulate() (s): genesis + calibration + solve")
    ax[0].set_ylabel("relative error")
    ax[0].set_title("Sneddon crack: error vs cost (labels: particles)")
    ax[1].set_xlabel("a / d (crack half-length / mean particle diameter)")
    ax[1].set_title("error vs resolution (red x: solver residual > 1e-8)")
    for a_ in ax:
        a_.grid(True, which="both", alpha=0.3)
    ax[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(dst, dpi=120)
    print("wrote", dst)


if __name__ == "__main__":
    main()
