# Chapter 6 production study as a workflow (issue 6): stand-in fractures -> mapper (the
# 16 maps of cases/ch6, Table 6.1 cases 1-8, nonplanar = zigzag vs planar equivalent) ->
# OPM Flow, one stage per map and per flow run, so editing one map reruns only its pair.
#   build/workflows/workflow run workflows/ch6.yaml          (~3 min: 16 flow runs)
# The same as cases/ch6/run_all.sh, with production curves of each run (stage
# production_figures) instead of its plots (cases/ch6/plot.py reads cases/ch6/out/ only). STAND-IN FRACTURES (cases/ch6/README.md): standin_fractures.py writes
# synthetic curving fractures, not fracsim output; it needs python3-h5py (setup.sh installs
# it). flow runs as in run_all.sh, with --enable-well-operability-check=false.
description: cases/ch6 maps (stand-in fractures) -> OPM Flow, nonplanar vs planar
out: ../out/ch6-workflow
stages:
  standin:
    kind: command
    inputs: [../cases/ch6/standin_fractures.py]
    run: [/usr/bin/python3, ../cases/ch6/standin_fractures.py, "${out}"]
    outputs: [standin_sr05.h5, standin_sr09.h5]
  map_case1_nonplanar:
    kind: mapper
    config: ../cases/ch6/case1_nonplanar.yaml
    set: {fractures.file: "${stages.standin.out}/standin_sr05.h5"}
    inputs: ["${stages.standin.out}/standin_sr05.h5"]
    args: [--quiet]
  flow_case1_nonplanar:
    kind: command
    inputs: ["${stages.map_case1_nonplanar.out}/eclipse"]
    run: [flow, "${stages.map_case1_nonplanar.out}/eclipse/CASE1_NONPLANAR.DATA", "--output-dir=${out}",
          --enable-well-operability-check=false]
    outputs: [CASE1_NONPLANAR.SMSPEC, CASE1_NONPLANAR.UNSMRY]
  map_case1_planar:
    kind: mapper
    config: ../cases/ch6/case1_planar.yaml
    set: {fractures.file: "${stages.standin.out}/standin_sr05.h5"}
    inputs: ["${stages.standin.out}/standin_sr05.h5"]
    args: [--quiet]
  flow_case1_planar:
    kind: command
    inputs: ["${stages.map_case1_planar.out}/eclipse"]
    run: [flow, "${stages.map_case1_planar.out}/eclipse/CASE1_PLANAR.DATA", "--output-dir=${out}",
          --enable-well-operability-check=false]
    outputs: [CASE1_PLANAR.SMSPEC, CASE1_PLANAR.UNSMRY]
  map_case2_nonplanar:
    kind: mapper
    config: ../cases/ch6/case2_nonplanar.yaml
    set: {fractures.file: "${stages.standin.out}/standin_sr09.h5"}
    inputs: ["${stages.standin.out}/standin_sr09.h5"]
    args: [--quiet]
  flow_case2_nonplanar:
    kind: command
    inputs: ["${stages.map_case2_nonplanar.out}/eclipse"]
    run: [flow, "${stages.map_case2_nonplanar.out}/eclipse/CASE2_NONPLANAR.DATA", "--output-dir=${out}",
          --enable-well-operability-check=false]
    outputs: [CASE2_NONPLANAR.SMSPEC, CASE2_NONPLANAR.UNSMRY]
  map_case2_planar:
    kind: mapper
    config: ../cases/ch6/case2_planar.yaml
    set: {fractures.file: "${stages.standin.out}/standin_sr09.h5"}
    inputs: ["${stages.standin.out}/standin_sr09.h5"]
    args: [--quiet]
  flow_case2_planar:
    kind: command
    inputs: ["${stages.map_case2_planar.out}/eclipse"]
    run: [flow, "${stages.map_case2_planar.out}/eclipse/CASE2_PLANAR.DATA", "--output-dir=${out}",
          --enable-well-operability-check=false]
    outputs: [CASE2_PLANAR.SMSPEC, CASE2_PLANAR.UNSMRY]
  map_case3_nonplanar:
    kind: mapper
    config: ../cases/ch6/case3_nonplanar.yaml
    set: {fractures.file: "${stages.standin.out}/standin_sr05.h5"}
    inputs: ["${stages.standin.out}/standin_sr05.h5"]
    args: [--quiet]
  flow_case3_nonplanar:
    kind: command
    inputs: ["${stages.map_case3_nonplanar.out}/eclipse"]
    run: [flow, "${stages.map_case3_nonplanar.out}/eclipse/CASE3_NONPLANAR.DATA", "--output-dir=${out}",
          --enable-well-operability-check=false]
    outputs: [CASE3_NONPLANAR.SMSPEC, CASE3_NONPLANAR.UNSMRY]
  map_case3_planar:
    kind: mapper
    config: ../cases/ch6/case3_planar.yaml
    set: {fractures.file: "${stages.standin.out}/standin_sr05.h5"}
    inputs: ["${stages.standin.out}/standin_sr05.h5"]
    args: [--quiet]
  flow_case3_planar:
    kind: command
    inputs: ["${stages.map_case3_planar.out}/eclipse"]
    run: [flow, "${stages.map_case3_planar.out}/eclipse/CASE3_PLANAR.DATA", "--output-dir=${out}",
          --enable-well-operability-check=false]
    outputs: [CASE3_PLANAR.SMSPEC, CASE3_PLANAR.UNSMRY]
  map_case4_nonplanar:
    kind: mapper
    config: ../cases/ch6/case4_nonplanar.yaml
    set: {fractures.file: "${stages.standin.out}/standin_sr09.h5"}
    inputs: ["${stages.standin.out}/standin_sr09.h5"]
    args: [--quiet]
  flow_case4_nonplanar:
    kind: command
    inputs: ["${stages.map_case4_nonplanar.out}/eclipse"]
    run: [flow, "${stages.map_case4_nonplanar.out}/eclipse/CASE4_NONPLANAR.DATA", "--output-dir=${out}",
          --enable-well-operability-check=false]
    outputs: [CASE4_NONPLANAR.SMSPEC, CASE4_NONPLANAR.UNSMRY]
  map_case4_planar:
    kind: mapper
    config: ../cases/ch6/case4_planar.yaml
    set: {fractures.file: "${stages.standin.out}/standin_sr09.h5"}
    inputs: ["${stages.standin.out}/standin_sr09.h5"]
    args: [--quiet]
  flow_case4_planar:
    kind: command
    inputs: ["${stages.map_case4_planar.out}/eclipse"]
    run: [flow, "${stages.map_case4_planar.out}/eclipse/CASE4_PLANAR.DATA", "--output-dir=${out}",
          --enable-well-operability-check=false]
    outputs: [CASE4_PLANAR.SMSPEC, CASE4_PLANAR.UNSMRY]
  map_case5_nonplanar:
    kind: mapper
    config: ../cases/ch6/case5_nonplanar.yaml
    set: {fractures.file: "${stages.standin.out}/standin_sr05.h5"}
    inputs: ["${stages.standin.out}/standin_sr05.h5"]
    args: [--quiet]
  flow_case5_nonplanar:
    kind: command
    inputs: ["${stages.map_case5_nonplanar.out}/eclipse"]
    run: [flow, "${stages.map_case5_nonplanar.out}/eclipse/CASE5_NONPLANAR.DATA", "--output-dir=${out}",
          --enable-well-operability-check=false]
    outputs: [CASE5_NONPLANAR.SMSPEC, CASE5_NONPLANAR.UNSMRY]
  map_case5_planar:
    kind: mapper
    config: ../cases/ch6/case5_planar.yaml
    set: {fractures.file: "${stages.standin.out}/standin_sr05.h5"}
    inputs: ["${stages.standin.out}/standin_sr05.h5"]
    args: [--quiet]
  flow_case5_planar:
    kind: command
    inputs: ["${stages.map_case5_planar.out}/eclipse"]
    run: [flow, "${stages.map_case5_planar.out}/eclipse/CASE5_PLANAR.DATA", "--output-dir=${out}",
          --enable-well-operability-check=false]
    outputs: [CASE5_PLANAR.SMSPEC, CASE5_PLANAR.UNSMRY]
  map_case6_nonplanar:
    kind: mapper
    config: ../cases/ch6/case6_nonplanar.yaml
    set: {fractures.file: "${stages.standin.out}/standin_sr09.h5"}
    inputs: ["${stages.standin.out}/standin_sr09.h5"]
    args: [--quiet]
  flow_case6_nonplanar:
    kind: command
    inputs: ["${stages.map_case6_nonplanar.out}/eclipse"]
    run: [flow, "${stages.map_case6_nonplanar.out}/eclipse/CASE6_NONPLANAR.DATA", "--output-dir=${out}",
          --enable-well-operability-check=false]
    outputs: [CASE6_NONPLANAR.SMSPEC, CASE6_NONPLANAR.UNSMRY]
  map_case6_planar:
    kind: mapper
    config: ../cases/ch6/case6_planar.yaml
    set: {fractures.file: "${stages.standin.out}/standin_sr09.h5"}
    inputs: ["${stages.standin.out}/standin_sr09.h5"]
    args: [--quiet]
  flow_case6_planar:
    kind: command
    inputs: ["${stages.map_case6_planar.out}/eclipse"]
    run: [flow, "${stages.map_case6_planar.out}/eclipse/CASE6_PLANAR.DATA", "--output-dir=${out}",
          --enable-well-operability-check=false]
    outputs: [CASE6_PLANAR.SMSPEC, CASE6_PLANAR.UNSMRY]
  map_case7_nonplanar:
    kind: mapper
    config: ../cases/ch6/case7_nonplanar.yaml
    set: {fractures.file: "${stages.standin.out}/standin_sr05.h5"}
    inputs: ["${stages.standin.out}/standin_sr05.h5"]
    args: [--quiet]
  flow_case7_nonplanar:
    kind: command
    inputs: ["${stages.map_case7_nonplanar.out}/eclipse"]
    run: [flow, "${stages.map_case7_nonplanar.out}/eclipse/CASE7_NONPLANAR.DATA", "--output-dir=${out}",
          --enable-well-operability-check=false]
    outputs: [CASE7_NONPLANAR.SMSPEC, CASE7_NONPLANAR.UNSMRY]
  map_case7_planar:
    kind: mapper
    config: ../cases/ch6/case7_planar.yaml
    set: {fractures.file: "${stages.standin.out}/standin_sr05.h5"}
    inputs: ["${stages.standin.out}/standin_sr05.h5"]
    args: [--quiet]
  flow_case7_planar:
    kind: command
    inputs: ["${stages.map_case7_planar.out}/eclipse"]
    run: [flow, "${stages.map_case7_planar.out}/eclipse/CASE7_PLANAR.DATA", "--output-dir=${out}",
          --enable-well-operability-check=false]
    outputs: [CASE7_PLANAR.SMSPEC, CASE7_PLANAR.UNSMRY]
  map_case8_nonplanar:
    kind: mapper
    config: ../cases/ch6/case8_nonplanar.yaml
    set: {fractures.file: "${stages.standin.out}/standin_sr09.h5"}
    inputs: ["${stages.standin.out}/standin_sr09.h5"]
    args: [--quiet]
  flow_case8_nonplanar:
    kind: command
    inputs: ["${stages.map_case8_nonplanar.out}/eclipse"]
    run: [flow, "${stages.map_case8_nonplanar.out}/eclipse/CASE8_NONPLANAR.DATA", "--output-dir=${out}",
          --enable-well-operability-check=false]
    outputs: [CASE8_NONPLANAR.SMSPEC, CASE8_NONPLANAR.UNSMRY]
  map_case8_planar:
    kind: mapper
    config: ../cases/ch6/case8_planar.yaml
    set: {fractures.file: "${stages.standin.out}/standin_sr09.h5"}
    inputs: ["${stages.standin.out}/standin_sr09.h5"]
    args: [--quiet]
  flow_case8_planar:
    kind: command
    inputs: ["${stages.map_case8_planar.out}/eclipse"]
    run: [flow, "${stages.map_case8_planar.out}/eclipse/CASE8_PLANAR.DATA", "--output-dir=${out}",
          --enable-well-operability-check=false]
    outputs: [CASE8_PLANAR.SMSPEC, CASE8_PLANAR.UNSMRY]
  production_figures:
    kind: command
    description: production curves (FOPR, FOPT, FPR) of each flow run, workflows/plot_production.py
    inputs:
      - "${stages.flow_case1_nonplanar.out}/CASE1_NONPLANAR.UNSMRY"
      - "${stages.flow_case1_planar.out}/CASE1_PLANAR.UNSMRY"
      - "${stages.flow_case2_nonplanar.out}/CASE2_NONPLANAR.UNSMRY"
      - "${stages.flow_case2_planar.out}/CASE2_PLANAR.UNSMRY"
      - "${stages.flow_case3_nonplanar.out}/CASE3_NONPLANAR.UNSMRY"
      - "${stages.flow_case3_planar.out}/CASE3_PLANAR.UNSMRY"
      - "${stages.flow_case4_nonplanar.out}/CASE4_NONPLANAR.UNSMRY"
      - "${stages.flow_case4_planar.out}/CASE4_PLANAR.UNSMRY"
      - "${stages.flow_case5_nonplanar.out}/CASE5_NONPLANAR.UNSMRY"
      - "${stages.flow_case5_planar.out}/CASE5_PLANAR.UNSMRY"
      - "${stages.flow_case6_nonplanar.out}/CASE6_NONPLANAR.UNSMRY"
      - "${stages.flow_case6_planar.out}/CASE6_PLANAR.UNSMRY"
      - "${stages.flow_case7_nonplanar.out}/CASE7_NONPLANAR.UNSMRY"
      - "${stages.flow_case7_planar.out}/CASE7_PLANAR.UNSMRY"
      - "${stages.flow_case8_nonplanar.out}/CASE8_NONPLANAR.UNSMRY"
      - "${stages.flow_case8_planar.out}/CASE8_PLANAR.UNSMRY"
      - plot_production.py
    run:
      - [/usr/bin/python3, plot_production.py, "${stages.flow_case1_nonplanar.out}/CASE1_NONPLANAR", -o, "${out}/case1_nonplanar.png"]
      - [/usr/bin/python3, plot_production.py, "${stages.flow_case1_planar.out}/CASE1_PLANAR", -o, "${out}/case1_planar.png"]
      - [/usr/bin/python3, plot_production.py, "${stages.flow_case2_nonplanar.out}/CASE2_NONPLANAR", -o, "${out}/case2_nonplanar.png"]
      - [/usr/bin/python3, plot_production.py, "${stages.flow_case2_planar.out}/CASE2_PLANAR", -o, "${out}/case2_planar.png"]
      - [/usr/bin/python3, plot_production.py, "${stages.flow_case3_nonplanar.out}/CASE3_NONPLANAR", -o, "${out}/case3_nonplanar.png"]
      - [/usr/bin/python3, plot_production.py, "${stages.flow_case3_planar.out}/CASE3_PLANAR", -o, "${out}/case3_planar.png"]
      - [/usr/bin/python3, plot_production.py, "${stages.flow_case4_nonplanar.out}/CASE4_NONPLANAR", -o, "${out}/case4_nonplanar.png"]
      - [/usr/bin/python3, plot_production.py, "${stages.flow_case4_planar.out}/CASE4_PLANAR", -o, "${out}/case4_planar.png"]
      - [/usr/bin/python3, plot_production.py, "${stages.flow_case5_nonplanar.out}/CASE5_NONPLANAR", -o, "${out}/case5_nonplanar.png"]
      - [/usr/bin/python3, plot_production.py, "${stages.flow_case5_planar.out}/CASE5_PLANAR", -o, "${out}/case5_planar.png"]
      - [/usr/bin/python3, plot_production.py, "${stages.flow_case6_nonplanar.out}/CASE6_NONPLANAR", -o, "${out}/case6_nonplanar.png"]
      - [/usr/bin/python3, plot_production.py, "${stages.flow_case6_planar.out}/CASE6_PLANAR", -o, "${out}/case6_planar.png"]
      - [/usr/bin/python3, plot_production.py, "${stages.flow_case7_nonplanar.out}/CASE7_NONPLANAR", -o, "${out}/case7_nonplanar.png"]
      - [/usr/bin/python3, plot_production.py, "${stages.flow_case7_planar.out}/CASE7_PLANAR", -o, "${out}/case7_planar.png"]
      - [/usr/bin/python3, plot_production.py, "${stages.flow_case8_nonplanar.out}/CASE8_NONPLANAR", -o, "${out}/case8_nonplanar.png"]
      - [/usr/bin/python3, plot_production.py, "${stages.flow_case8_planar.out}/CASE8_PLANAR", -o, "${out}/case8_planar.png"]
    outputs: [case1_nonplanar.png, case1_planar.png, case2_nonplanar.png, case2_planar.png, case3_nonplanar.png, case3_planar.png, case4_nonplanar.png, case4_planar.png, case5_nonplanar.png, case5_planar.png, case6_nonplanar.png, case6_planar.png, case7_nonplanar.png, case7_planar.png, case8_nonplanar.png, case8_planar.png]
