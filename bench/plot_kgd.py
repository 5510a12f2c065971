#!/usr/bin/python3
"""Plot bench_kgd's CSV: error against the KGD formulas and against the reference run
versus wall time, one point per knob setting.  usage: plot_kgd.py bench_kgd.csv out.png"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["steps"] != "failed"]
fig, ax = plt.subplots(1, 2, figsize=(10, 4))
for r in rows:
    w = float(r["wall_s"])
    ax[0].scatter(w, 100 * float(r["mean_abs_p_err"]), c="C0")
    ax[0].scatter(w, 100 * float(r["mean_abs_a_err"]), c="C1", marker="s")
    ax[0].annotate(r["run"], (w, 100 * float(r["mean_abs_p_err"])), fontsize=8)
    ax[1].scatter(w, 100 * float(r["p_vs_ref"]), c="C0")
    ax[1].scatter(w, 100 * float(r["a_vs_ref"]), c="C1", marker="s")
    ax[1].annotate(r["run"], (w, 100 * float(r["p_vs_ref"])), fontsize=8)
ax[0].set_title("against the KGD formulas (mean |error|)")
ax[1].set_title("against the reference run")
for a in ax:
    a.set_xlabel("wall time (s)")
    a.set_ylabel("error (%): circles p, squares a")
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
print("wrote", sys.argv[2])
