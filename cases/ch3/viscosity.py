#!/usr/bin/python3
"""The six-cluster scene of section 3.1.4.1 over a range of viscosities, with each run's
dimensionless toughness (why 80x the viscosity does not change this lattice's pattern).

  cases/ch3/viscosity.py OUT_DIR [--viscosities 10,800,8000,80000] [--seed 11]
                         [--radius-scale 2] [--jobs 1] [--fracsim build/fracsim/fracsim]

Runs cases/ch3/full/six_clusters_10cP.yaml with the radii multiplied by --radius-scale (2:
the slow test's 10 303 discs), `seed:` and the viscosity replaced, skipping runs whose
summary.json exists. The lattice's K_Ic at that resolution is measured by its own test
(cases/verification/kic.yaml scaled to the scene's particle radii and a crack of ten mean
diameters half-length, seeds 3 and 4; K_Ic = p_c sqrt(pi a)). Each run gets
K_m = K' / (E'^3 mu' Q0)^(1/4) (K' = 4 sqrt(2/pi) K_Ic, mu' = 12 mu), for Q0 the whole pump
rate per unit height in one fracture and for a sixth of it (K_m > ~4: toughness dominated,
< ~1: viscosity dominated; Detournay 2004). Writes OUT_DIR/viscosity.md.
"""
import argparse
import json
import math
import os
import platform
import re
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import h5py

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
from seeds import run_fracsim, scene_text  # noqa: E402
from trends import trends  # noqa: E402

FT = 0.3048
BBL = 0.158987294928


def run(fracsim, scene, out):
    rc = run_fracsim(fracsim, scene, out)
    if rc != 0:
        sys.exit(f"{scene}: fracsim exited {rc}; log {out}.log")


def measure_kic(fracsim, out_dir, r_min, r_max, seed):
    """K_Ic (Pa m^0.5) of the lattice with radii r_min..r_max (m), crack half-length 10 mean
    diameters, from the first break of the pressure ramp (as tests/fracsim/verification_kgd)."""
    half = 10 * (r_min + r_max)
    w = 6 * half
    # Ramp to about twice p_c: kic.yaml's radii 0.08-0.12 m gave 10.8 MPa m^0.5, and a
    # lattice's K_Ic grows as the square root of its particle size.
    guess = 10.8e6 * math.sqrt((r_min + r_max) / 0.2)
    pmax = 2 * guess / math.sqrt(math.pi * half)
    text = open(os.path.join(ROOT, "cases/verification/kic.yaml")).read()
    text = re.sub(r"(?m)^seed: .*$", f"seed: {seed}", text)
    text = re.sub(r"(?m)^domain: .*$",
                  f"domain: {{width: {w:.6g} m, height: {w:.6g} m, boundary: sneddon_far_field}}",
                  text)
    text = re.sub(r"(?m)^particles: .*$", f"particles: {{r_min: {r_min:.6g} m, r_max: {r_max:.6g} m}}",
                  text)
    text = re.sub(r"(?m)^  - \{center: .*$",
                  f"  - {{center: [{w / 2:.6g} m, {w / 2:.6g} m], length: {2 * half:.6g} m, "
                  f"angle: 0 deg, pressure: {pmax:.6g} Pa}}", text)
    scene = os.path.join(out_dir, f"kic_seed{seed}.yaml")
    with open(scene, "w") as f:
        f.write(text)
    out = os.path.join(out_dir, f"kic_seed{seed}")
    run(fracsim, scene, out)
    with h5py.File(os.path.join(out, "result.h5"), "r") as h:
        t = h["events/time"][...]
    if len(t) == 0:
        sys.exit(f"{scene}: no bond broke up to {pmax:.4g} Pa")
    return t.min() * pmax * math.sqrt(math.pi * half)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--viscosities", default="10,800,8000,80000")
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--radius-scale", type=float, default=2)
    ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--fracsim", default=os.path.join(ROOT, "build/fracsim/fracsim"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    base = os.path.join(ROOT, "cases/ch3/full/six_clusters_10cP.yaml")
    text0 = scene_text(base, a.radius_scale, a.seed)
    if "fluid: {viscosity: 10 cP}" not in text0:
        sys.exit(f"{base}: expected the line 'fluid: {{viscosity: 10 cP}}'")
    rate = re.search(r"rate: ([0-9.]+) bbl/min", text0)
    height = re.search(r"thickness: ([0-9.]+) ft", text0)
    if not rate or not height:
        sys.exit(f"{base}: expected a stage 'rate: N bbl/min' and 'thickness: N ft'")
    q0 = float(rate.group(1)) * BBL / 60 / (float(height.group(1)) * FT)  # m^2/s
    viscosities = [float(v) for v in a.viscosities.split(",")]

    def one(cp):
        name = f"six_clusters_{cp:g}cP"
        scene = os.path.join(a.out, name + ".yaml")
        with open(scene, "w") as f:
            f.write(text0.replace("fluid: {viscosity: 10 cP}", f"fluid: {{viscosity: {cp:g} cP}}"))
        run(a.fracsim, scene, os.path.join(a.out, name))
        return cp, os.path.join(a.out, name)

    with ThreadPoolExecutor(max_workers=a.jobs) as pool:
        runs = list(pool.map(one, viscosities))
    r_min, r_max = 0.4 * a.radius_scale * FT, 0.6 * a.radius_scale * FT
    kics = [measure_kic(a.fracsim, a.out, r_min, r_max, s) for s in (3, 4)]
    kic = sum(kics) / len(kics)
    lines = [f"# Six clusters over viscosity ({platform.node()}, {time.strftime('%Y-%m-%d %H:%M')})",
             "", "`" + " ".join(sys.argv) + "`", "",
             f"Lattice K_Ic at radii {r_min:.4g}-{r_max:.4g} m: "
             + ", ".join(f"{k / 1e6:.2f}" for k in kics) + f" (seeds 3, 4), mean {kic / 1e6:.2f} MPa m^0.5; "
             f"Q0 = {q0:.4g} m^2/s.", "",
             "| viscosity cP | K_m (Q0) | K_m (Q0/6) | initiated | mean length m | lengths m | "
             "breaks | breakdown MPa | final MPa | wall s |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for cp, out in runs:
        s = json.load(open(os.path.join(out, "summary.json")))
        row = trends(out)
        ep = s["elastic"]["plane_strain_modulus_Pa"]
        kp = 4 * math.sqrt(2 / math.pi) * kic
        km = [kp / (ep ** 3 * 12 * cp * 1e-3 * q) ** 0.25 for q in (q0, q0 / 6)]
        w = s["wellbores"][0]
        wall = open(out + ".wall").read().strip() if os.path.exists(out + ".wall") else "-"
        lines.append(f"| {cp:g} | {km[0]:.2f} | {km[1]:.2f} | {row['initiated']} | "
                     f"{row['mean_length_m']} | {row['length_m']} | {s['broken_bonds']} | "
                     f"{w['breakdown_pressure_Pa'] / 1e6:.1f} | {w['final_pressure_Pa'] / 1e6:.1f} | "
                     f"{wall} |")
    text = "\n".join(lines) + "\n"
    with open(os.path.join(a.out, "viscosity.md"), "w") as f:
        f.write(text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
