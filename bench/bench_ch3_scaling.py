#!/usr/bin/python3
"""Six-cluster chapter 3 scene (cases/ch3/full/six_clusters_10cP.yaml) at several particle
sizes: wall time per phase from summary.json, breaks, and the cost of one break.

  bench/bench_ch3_scaling.py OUT_DIR [--scales 4,2,1] [--fracsim build/fracsim/fracsim]
                             [--timeout 3600]

Scale s multiplies the dissertation's radii 0.4-0.6 ft (s = 1: ~51 000 discs; s = 4: the
test resolution). Writes OUT_DIR/scaling.csv and OUT_DIR/scaling.md (machine, load, command).
A run that exceeds the timeout is reported as such, with the time it had used.
"""
import argparse
import csv
import json
import os
import platform
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PHASES = ["genesis", "calibration", "in_situ_stress", "flow_setup", "flow", "mechanics",
          "breaking", "output"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--scales", default="4,2,1")
    ap.add_argument("--fracsim", default=os.path.join(ROOT, "build/fracsim/fracsim"))
    ap.add_argument("--scene", default=os.path.join(ROOT, "cases/ch3/full/six_clusters_10cP.yaml"))
    ap.add_argument("--timeout", type=float, default=3600)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    text = open(a.scene).read()
    rows = []
    for s in [float(v) for v in a.scales.split(",")]:
        name = f"scale{s:g}"
        scene = re.sub(r"particles: \{r_min: [0-9.]+ ft, r_max: [0-9.]+ ft\}",
                       f"particles: {{r_min: {0.4 * s:g} ft, r_max: {0.6 * s:g} ft}}", text)
        # A well along the bottom row (y = r_max, cases/ch3/make_scenes.py) follows the row.
        scene = re.sub(r", 0\.6 ft\]", f", {0.6 * s:g} ft]", scene)
        path = os.path.join(a.out, name + ".yaml")
        with open(path, "w") as f:
            f.write(scene)
        run_dir = os.path.join(a.out, name)
        load = os.getloadavg()[0]
        t0 = time.monotonic()
        row = {"scale": s, "load_before": round(load, 2)}
        try:
            with open(os.path.join(a.out, name + ".log"), "w") as log:
                p = subprocess.run([a.fracsim, "run", path, "--out", run_dir, "--quiet"],
                                   stdout=log, stderr=subprocess.STDOUT, timeout=a.timeout)
            row["exit"] = p.returncode
        except subprocess.TimeoutExpired:
            row["exit"] = "timeout"
        row["wall_s"] = round(time.monotonic() - t0, 1)
        sj = os.path.join(run_dir, "summary.json")
        if row["exit"] == 0 and os.path.exists(sj):
            j = json.load(open(sj))
            row["particles"] = j["particles"]
            row["breaks"] = j["broken_bonds"]
            row["end_time_s"] = j["end_time_s"]
            row["steps"] = j.get("flow_steps")
            row["passes"] = j.get("coupling_passes")
            row["fallbacks"] = j.get("relaxation_fallbacks")
            for ph in PHASES:
                row[ph] = round(j["timing_s"].get(ph, 0.0), 2)
            row["total"] = round(j["timing_s"]["total"], 1)
            work = row["flow"] + row["mechanics"] + row["breaking"]
            row["s_per_break"] = round(work / max(1, row["breaks"]), 3)
        rows.append(row)
        print(row, flush=True)
    keys = sorted({k for r in rows for k in r}, key=lambda k: (
        ["scale", "particles", "breaks", "end_time_s", "steps", "passes", "fallbacks", "exit",
         "wall_s", "total"] + PHASES +
        ["s_per_break", "load_before"]).index(k))
    with open(os.path.join(a.out, "scaling.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, keys)
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(a.out, "scaling.md"), "w") as f:
        f.write(f"machine: {platform.node()} {platform.machine()}, {os.cpu_count()} cores; "
                f"command: {' '.join(sys.argv)}\n\n")
        f.write("| " + " | ".join(keys) + " |\n|" + "---|" * len(keys) + "\n")
        for r in rows:
            f.write("| " + " | ".join(str(r.get(k, "")) for k in keys) + " |\n")


if __name__ == "__main__":
    main()
