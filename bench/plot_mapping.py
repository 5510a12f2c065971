#!/usr/bin/python3
"""Plot bench_mapping's CSV: mapping accuracy vs grid size and vs cost.

Left: |relative error| of the end-to-end fracture transmissibility (steady flow between the
fracture's end cells against the analytic C h / L) with and without the path-length
correction, and of the cumulative production of the two BHP producers against the finest
grid, vs cell size. Right: the same errors (corrected mapping) vs the wall time of mapping
+ built-in flow (production run).

Usage: /usr/bin/python3 bench/plot_mapping.py mapping.csv docs/figures/mapping_accuracy_cost.png
(Debian's python3 has matplotlib; the pyenv python3 on PATH may not.)
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else "mapping.csv"
    dst = sys.argv[2] if len(sys.argv) > 2 else "mapping_accuracy_cost.png"
    rows = sorted(csv.DictReader(open(src)), key=lambda r: float(r["dx"]))
    dx = [float(r["dx"]) for r in rows]
    cost = [float(r["map_s"]) + float(r["flow_s"]) for r in rows]
    floor = 1e-5

    def col(name, skip_finest=False):
        v = [max(abs(float(r[name])), floor) for r in rows]
        return v[1:] if skip_finest else v

    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    ax[0].loglog(dx, col("terr_f1"), "o-", color="C0", label="T end-to-end, F1 (straight)")
    ax[0].loglog(dx, col("terr_f2"), "s-", color="C1", label="T end-to-end, F2 (curved)")
    ax[0].loglog(dx, col("terr_f1_raw"), "o:", color="C0", label="T, F1, no path correction")
    ax[0].loglog(dx, col("terr_f2_raw"), "s:", color="C1", label="T, F2, no path correction")
    if "terr_f3" in rows[0]:
        ax[0].loglog(dx, col("terr_f3"), "D-", color="C4", label="T end-to-end, F3 (DEM-like, wiggling)")
    # production errors are against the finest grid, which is therefore left out
    ax[0].loglog(dx[1:], col("err_f1", True), "^--", color="C2", label="cum. prod. F1 vs finest")
    ax[0].loglog(dx[1:], col("err_f2", True), "v--", color="C3", label="cum. prod. F2 vs finest")
    ax[0].set_xlabel("cell size dx = dy (m)")
    ax[0].set_ylabel("|relative error|")
    ax[0].set_title("Zigzag mapping: accuracy vs cell size")
    ax[0].grid(True, which="both", alpha=0.3)
    ax[0].legend(fontsize=7)

    ax[1].loglog(cost, col("terr_f1"), "o-", color="C0", label="T end-to-end, F1")
    ax[1].loglog(cost, col("terr_f2"), "s-", color="C1", label="T end-to-end, F2")
    ax[1].loglog(cost[1:], col("err_f1", True), "^--", color="C2", label="cum. prod. F1")
    ax[1].loglog(cost[1:], col("err_f2", True), "v--", color="C3", label="cum. prod. F2")
    for x, y, r in zip(cost, col("terr_f2"), rows):
        ax[1].annotate(f"{r['n']}$^2$", (x, y), textcoords="offset points", xytext=(4, 4),
                       fontsize=7)
    ax[1].set_xlabel("mapping + built-in flow wall time (s)")
    ax[1].set_ylabel("|relative error|")
    ax[1].set_title("accuracy vs cost")
    ax[1].grid(True, which="both", alpha=0.3)
    ax[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(dst, dpi=120)
    print(f"wrote {dst}")


if __name__ == "__main__":
    main()
