#!/usr/bin/python3
"""Figure of a mapped grid (mapper's grid.h5): horizontal permeability kx in mD (log scale)
and porosity of one layer, the fracture cells outlined, the OpenFOAM case's well cells
marked when the map folder has one.

  mapper/plot_grid.py MAP_DIR [-o OUT.png] [--layer K]    (default MAP_DIR/grid.png, K = 0)
"""
import argparse
import os
import re

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402

MD = 9.869233e-16  # m^2 per mD


def well_cells(map_dir, nx, ny):
    """(name, [(i, j, k), ...]) of each well of MAP_DIR/openfoam/constant/wells."""
    path = os.path.join(map_dir, "openfoam", "constant", "wells")
    if not os.path.exists(path):
        return []
    text = open(path).read()
    out = []
    for name, cells in re.findall(r"(\w+)\s*\{[^{}]*?cells\s*\(([\d\s]*)\)", text):
        ids = [int(c) for c in cells.split()]
        out.append((name, [(c % nx, (c // nx) % ny, c // (nx * ny)) for c in ids]))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("map", help="mapper output folder (grid.h5) or a grid.h5 file")
    ap.add_argument("-o", "--out")
    ap.add_argument("--layer", type=int, default=0)
    a = ap.parse_args()
    map_dir = a.map if os.path.isdir(a.map) else os.path.dirname(a.map)
    h5 = os.path.join(a.map, "grid.h5") if os.path.isdir(a.map) else a.map
    with h5py.File(h5, "r") as f:
        nx, ny, nz = (int(f.attrs[k]) for k in ("nx", "ny", "nz"))
        dx, dy = float(f.attrs["dx"]), float(f.attrs["dy"])
        x0, y0 = (float(v) for v in f.attrs["origin"][:2])
        kx, phi, frac = f["kx"][:] / MD, f["porosity"][:], f["fracture"][:]
    k = min(max(a.layer, 0), nz - 1)
    same = all(np.array_equal(kx[0], kx[i]) for i in range(nz))
    ext = (x0, x0 + nx * dx, y0, y0 + ny * dy)
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.8))
    layer = f"layer {k + 1} of {nz}" + (" (all layers alike)" if same and nz > 1 else "")
    im = axs[0].imshow(kx[k], origin="lower", extent=ext, cmap="viridis",
                       norm=LogNorm(kx[k].min(), max(kx[k].max(), kx[k].min() * 10)),
                       interpolation="nearest")
    fig.colorbar(im, ax=axs[0], label="kx (mD)", shrink=0.85)
    axs[0].set_title(f"permeability kx, {layer}", fontsize=10)
    im = axs[1].imshow(phi[k], origin="lower", extent=ext, cmap="cividis", interpolation="nearest")
    fig.colorbar(im, ax=axs[1], label="porosity", shrink=0.85)
    axs[1].set_title(f"porosity, {int((frac[k] > 0).sum())} fracture cells outlined", fontsize=10)
    xc = x0 + (np.arange(nx) + 0.5) * dx
    yc = y0 + (np.arange(ny) + 0.5) * dy
    wells = well_cells(map_dir, nx, ny)
    for ax in axs:
        if (frac[k] > 0).any():
            ax.contour(xc, yc, (frac[k] > 0).astype(float), levels=[0.5], colors="r", linewidths=0.7)
        for name, cells in wells:
            c = [(i, j) for i, j, kk in cells if kk == k] or [(i, j) for i, j, _ in cells[:1]]
            for i, j in c:
                ax.plot(xc[i], yc[j], "w*", ms=11, mec="k")
                ax.annotate(name, (xc[i], yc[j]), textcoords="offset points", xytext=(6, 6),
                            color="w", fontsize=8)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
    fig.suptitle(f"mapped grid {nx} x {ny} x {nz} ({os.path.abspath(h5)})", fontsize=8)
    fig.tight_layout()
    out = a.out or os.path.join(map_dir, "grid.png")
    fig.savefig(out, dpi=90)
    plt.close(fig)
    print(out)


if __name__ == "__main__":
    main()
