# Chapter 7 as a workflow (issue 6): the EnKF with the covariance-matrix method on the
# single-phase 20 x 20 case of cases/ch7 (seed section 7.4.1; docs/assim.md "Chapter 7
# case"), with assim's figures (ln k before and after, ensemble fans, cells).
#   build/workflows/workflow run workflows/ch7.yaml --only reduced   # seconds: 40 members
#   build/workflows/workflow run workflows/ch7.yaml                  # all three (~3 min)
# Outputs under out/ch7-workflow/: reduced/, accurate/, hypotheses/, each with assim.h5,
# summary.json (hypotheses ranked) and figures/. The full-size cases run their members
# inline here (`queue.kind: inline`: the same numbers as the shipped local queue, without a
# process per member; docs/assim.md).
description: cases/ch7 EnKF (covariance-matrix method), reduced and full size, with figures
out: ../out/ch7-workflow
stages:
  reduced:
    kind: assim
    description: 40 members, 30 + 30 days, hypotheses h1_true, h2_up, h6_large_pos (the test case)
    config: ../cases/ch7/reduced.yaml
    set:
      output.figures: true
    args: [--quiet]
  accurate:
    kind: assim
    description: accurate fracture knowledge (7.4.1.2), 200 members, 100 + 100 days
    config: ../cases/ch7/accurate.yaml
    set:
      queue.kind: inline
      output.figures: true
    args: [--quiet]
  hypotheses:
    kind: assim
    description: the seven open-fracture placements of 7.4.1.3, 200 members each
    config: ../cases/ch7/hypotheses.yaml
    set:
      queue.kind: inline
      output.figures: true
    args: [--quiet]
