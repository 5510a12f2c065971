#!/usr/bin/python3
"""The chapter 3 trends from finished runs' summary.json (issue 3's validation numbers).

  cases/ch3/trends.py RUN_DIR [RUN_DIR ...]     (each the --out of a cases/ch3 scene)

Per run, by the scene's name:
  two_simultaneous_*: each fracture's tip deviation from S_Hmax (the line from its cluster
      to its farthest tip), signed + when the tip moved away from the other cluster; and
      the pair's mean signed deviation.
  two_sequential_*: the horizontal distance from the second fracture's tip to the first
      cluster (smaller: closer to the first fracture); none when the run ended before
      the second cluster took fluid.
  six_clusters_*: clusters initiated (a fracture of at least 3 broken bonds) and their
      mean length.
An interrupted run (stop_reason "interrupted by signal ...") gives no measure.
"""
import json
import math
import os
import sys


def signed_away(f, other_x):
    dx = f["tip_m"][0] - f["source_m"][0]
    dy = f["tip_m"][1] - f["source_m"][1]
    ang = math.degrees(math.atan2(abs(dx), abs(dy)))
    return ang if dx * (f["source_m"][0] - other_x) > 0 else -ang


def trends(run):
    s = json.load(open(os.path.join(run, "summary.json")))
    name = os.path.basename(os.path.normpath(run))
    fr = s["fractures"]
    row = {"run": name, "breaks": s["broken_bonds"], "end_s": round(s["end_time_s"], 1),
           "stop": s.get("stop_reason", "")}
    if row["stop"].startswith("interrupted"):  # SIGINT/SIGTERM: an incomplete run, no sample
        return row
    if name.startswith("two_simultaneous") and len(fr) == 2:
        away = [signed_away(fr[k], fr[1 - k]["source_m"][0]) for k in (0, 1)]
        row["away_deg"] = [round(a, 1) for a in away]
        row["mean_away_deg"] = round(sum(away) / 2, 1)
        row["length_m"] = [round(f["length_m"], 1) for f in fr]
    elif name.startswith("two_sequential") and len(fr) == 2:
        # Clusters in the scene's order: the first pumped is clusters[0].
        first, second = fr[0], fr[1]
        taken = s["wellbores"][0]["clusters"][1]["volume_taken_m3"]
        if taken <= 0:  # the run ended (stop_at_boundary) before the second stage: no sample
            row["second_stage"] = "never pumped"
            return row
        row["second_tip_to_first_cluster_m"] = round(
            abs(second["tip_m"][0] - first["source_m"][0]), 2)
        row["length_m"] = [round(f["length_m"], 1) for f in fr]
        row["second_dev_deg"] = round(second["tip_deviation_deg"], 1)
    elif name.startswith("six_clusters"):
        grown = [f for f in fr if f["broken_bonds"] >= 3]
        row["initiated"] = len(grown)
        row["mean_length_m"] = round(sum(f["length_m"] for f in grown) / max(1, len(grown)), 1)
        row["length_m"] = [round(f["length_m"], 1) for f in fr]
    return row


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for run in sys.argv[1:]:
        print(json.dumps(trends(run)))
