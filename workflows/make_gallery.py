#!/usr/bin/python3
"""Regenerates docs/figures/gallery/ (the PNGs docs/gallery.md shows) from a quickstart run.

  workflows/make_gallery.py [QUICKSTART_OUT] [--opm BASE] [--build BUILD]

QUICKSTART_OUT is the output root of `workflow run workflows/quickstart.yaml` (default
out/quickstart, the README's main job). When it has no complete run the workflow is run
there first with BUILD/workflows/workflow (default build/). --opm BASE adds the production
curves of an OPM Flow run (BASE.UNSMRY, e.g. a stage of workflows/ch6.yaml). Each figure
is stored as a 256-colour PNG (Pillow), which keeps it below 200 kB; the script fails if
one is larger.
"""
import argparse
import os
import subprocess
import sys

from PIL import Image

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
GALLERY = os.path.join(ROOT, "docs", "figures", "gallery")
LIMIT = 200 * 1024
# gallery name -> file of the quickstart run
FIGURES = {
    "fractures.png": "frac_figure/fractures.png",
    "fields.png": "frac_figure/fields.png",
    "wellbore.png": "frac_figure/wellbore.png",
    "events.png": "frac_figure/events.png",
    "grid.png": "map_figure/grid.png",
    "production.png": "darcy_figure/production.png",
    "enkf_fans.png": "enkf/figures/fans_mapped.png",
    "enkf_ln_k.png": "enkf/figures/ln_k_mapped.png",
    "enkf_cells.png": "enkf/figures/cells_mapped.png",
}


def store(src, name):
    dst = os.path.join(GALLERY, name)
    Image.open(src).convert("RGB").quantize(colors=256).save(dst, optimize=True)
    size = os.path.getsize(dst)
    print(f"{dst}  {size / 1024:.0f} kB  (from {src})")
    if size > LIMIT:
        sys.exit(f"make_gallery.py: {dst} is {size / 1024:.0f} kB, over {LIMIT // 1024} kB")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("out", nargs="?", default=os.path.join(ROOT, "out", "quickstart"))
    ap.add_argument("--opm", help="base name of an OPM Flow run (BASE.UNSMRY)")
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    a = ap.parse_args()
    if not all(os.path.exists(os.path.join(a.out, f)) for f in FIGURES.values()):
        wf = os.path.join(a.build, "workflows", "workflow")
        subprocess.run([wf, "run", os.path.join(ROOT, "workflows", "quickstart.yaml"), "--out", a.out],
                       check=True)
    os.makedirs(GALLERY, exist_ok=True)
    for name, rel in FIGURES.items():
        store(os.path.join(a.out, rel), name)
    if a.opm:
        tmp = os.path.join(GALLERY, ".production_opm.tmp.png")
        subprocess.run([sys.executable, os.path.join(ROOT, "workflows", "plot_production.py"), a.opm,
                        "-o", tmp], check=True)
        store(tmp, "production_opm.png")
        os.remove(tmp)


if __name__ == "__main__":
    main()
