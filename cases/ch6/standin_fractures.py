#!/usr/bin/python3
"""STAND-IN fracture sets for the chapter 6 production study.

NOT fracsim output. fracsim's chapter 3-scale runs (200 ft x 200 ft, six fractures
from a horizontal well, Table 6.2) do not exist yet; until they do, this script writes
synthetic nonplanar fractures in fracsim's /fractures layout (x0, y0, x1, y1, aperture
[m], kind) so the mapper -> OPM Flow -> plot chain can be exercised end to end.

Geometry (plan view, SI metres): a horizontal well along x at y = WELL_Y; n_f = 6
transverse fractures, two wings each, grown from the well in short (~0.5 m, DEM-bond
scale) straight segments. Each wing curves away from the centre of the stage (a
stress-shadow-like drift) and wiggles; the lower the stress anisotropy contrast
(S_hmin/S_Hmax closer to 1), the stronger the curvature. Apertures taper to the tips
(b = b0 sqrt(1 - (s/h)^2)) and carry a few pinch points (aperture x 0.1) where the
DEM would show fracture interaction. Only the anisotropy changes the stand-in
geometry; the permeability/porosity dependence of the real DEM fractures is not modelled.

Usage: standin_fractures.py OUT_DIR   -> OUT_DIR/standin_sr05.h5, OUT_DIR/standin_sr09.h5
"""
import math
import os
import sys

import h5py
import numpy as np

FT = 0.3048
L = 200 * FT                 # domain side (Table 6.2), m
NY = 40                      # must match grid.ny of the maps (well on the centre of row NY/2)
WELL_Y = (NY // 2 + 0.5) * L / NY
N_F = 6                      # Table 6.2
SEG = 0.5                    # segment length, m
B0 = 1.0e-3                  # aperture at the wellbore, m

# ratio -> (outward drift at the tip [m], wiggle amplitude [m], pinch points per wing)
STYLE = {0.5: (2.0, 0.4, 1), 0.9: (5.0, 1.2, 2)}


def wing(x_w, sign, half, drift, wiggle, pinches, rng):
    n = max(4, int(round(half / SEG)))
    s = np.linspace(0.0, half, n + 1)
    xc = L / 2
    out = (x_w - xc) / (L / 2)                      # -1..1, outer fractures drift most
    phase = rng.uniform(0, 2 * math.pi)
    x = x_w + drift * out * (s / half) ** 2 + wiggle * np.sin(2 * math.pi * s / 9.0 + phase) * (s / half)
    y = WELL_Y + sign * s
    x = np.clip(x, 0.3, L - 0.3)
    y = np.clip(y, 0.3, L - 0.3)
    smid = 0.5 * (s[1:] + s[:-1])
    b = B0 * np.sqrt(np.maximum(1.0 - (smid / half) ** 2, 0.0))
    for _ in range(pinches):
        k = rng.integers(int(0.2 * n), int(0.8 * n))
        b[k] *= 0.1
    return x[:-1], y[:-1], x[1:], y[1:], b


def fracture_set(ratio, seed):
    drift, wiggle, pinches = STYLE[ratio]
    rng = np.random.default_rng(seed)
    cols = {k: [] for k in ("x0", "y0", "x1", "y1", "aperture")}
    for i in range(N_F):
        x_w = L * (i + 0.5) / N_F
        for sign in (1, -1):
            half = rng.uniform(0.62, 0.80) * (L / 2)   # 62-80% of the half-domain
            for k, v in zip(cols, wing(x_w, sign, half, drift, wiggle, pinches, rng)):
                cols[k].append(v)
    return {k: np.concatenate(v) for k, v in cols.items()}


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "out")
    os.makedirs(out, exist_ok=True)
    for ratio, tag, seed in ((0.5, "sr05", 605), (0.9, "sr09", 609)):
        f = fracture_set(ratio, seed)
        path = os.path.join(out, f"standin_{tag}.h5")
        with h5py.File(path, "w") as h:
            h.attrs["units"] = "SI"
            h.attrs["scene"] = f"STAND-IN (not fracsim): ch6 synthetic nonplanar fractures, Shmin/SHmax={ratio}"
            h.attrs["version"] = "standin_fractures.py"
            h.attrs["seed"] = np.int64(seed)
            g = h.create_group("fractures")
            for k in ("x0", "y0", "x1", "y1", "aperture"):
                g.create_dataset(k, data=f[k].astype(np.float64))
            g.create_dataset("kind", data=np.zeros(f["x0"].size, dtype=np.int32))
            g.attrs["kind_codes"] = "0 hydraulic/mechanical, 1 natural/pre-existing"
            g.attrs["standin"] = "synthetic stand-in until fracsim's chapter 3 runs exist"
        print(f"{path}: {f['x0'].size} segments")


if __name__ == "__main__":
    main()
