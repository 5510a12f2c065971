#!/usr/bin/python3
"""Plot of bench_assim's CSVs: bench_assim_plot.py OUTDIR PNG"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(p):
    with open(p) as f:
        return list(csv.DictReader(f))


out, png = sys.argv[1], sys.argv[2]
fig, axs = plt.subplots(1, 3, figsize=(14, 4))
u = rows(out + "/update_time.csv")
for nd in ("6", "300"):
    for n in sorted({r["n"] for r in u}, key=int):
        rs = [r for r in u if r["n"] == n and r["nd"] == nd]
        axs[0].loglog([int(r["N"]) for r in rs], [1e3 * float(r["seconds"]) for r in rs],
                      "o-" if nd == "6" else "s--", label=f"n={n}, {nd} data")
axs[0].set_xlabel("members N")
axs[0].set_ylabel("analysis (ms)")
axs[0].legend(fontsize=7)
a = rows(out + "/accuracy.csv")
full = [r for r in a if r["cycles"] == "100"]
ax = axs[1]
ax.plot([int(r["members"]) for r in full], [float(r["parameter_rms"]) for r in full], "o-",
        label="parameter RMS (all cells)")
ax.plot([int(r["members"]) for r in full], [float(r["open_fracture_error"]) for r in full], "s-",
        label="ln k error, open fracture")
ax.set_xlabel("members N (100 cycles)")
ax.set_ylabel("ln(k / mD) error")
ax2 = ax.twinx()
ax2.plot([int(r["members"]) for r in full], [float(r["seconds"]) for r in full], "k^:",
         label="wall time")
ax2.set_ylabel("wall (s)")
ax.legend(fontsize=7, loc="upper center")
byk = sorted([r for r in a if r["members"] == "100"], key=lambda r: int(r["cycles"]))
axs[2].plot([int(r["data"]) for r in byk], [float(r["parameter_rms"]) for r in byk], "o-",
            label="parameter RMS")
axs[2].plot([int(r["data"]) for r in byk], [float(r["open_fracture_error"]) for r in byk], "s-",
            label="open-fracture error")
axs[2].set_xlabel("assimilated data (N = 100)")
axs[2].legend(fontsize=7)
fig.tight_layout()
fig.savefig(png, dpi=110)
