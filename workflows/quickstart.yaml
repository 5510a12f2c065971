# Quickstart pipeline (issue 6): a small injection scene -> fractures -> mapped grid ->
# OpenFOAM Darcy run of the mapped case; and the fractures' mask on a coarse grid -> EnKF
# with a small ensemble (workflows/quickstart_assim.yaml).
#   build/workflows/workflow run workflows/quickstart.yaml
# Outputs under out/quickstart-workflow/ (relative to this file: ../out/...), one folder
# per stage, logs in logs/. A second run skips every stage that is up to date.
#
# The scene is cases/quickstart.yaml (16 m x 16 m, a cemented well with two perforation
# clusters; about 20-30 s), mapped by cases/mapper/quickstart_map.yaml (64 x 64 x 4 over
# the same 16 m). The *_figure stages draw PNG figures (matplotlib, /usr/bin/python3) of
# the fractures and fields, the mapped grid and the production; assim draws its own.
description: injection scene -> fractures -> mapped grid -> OpenFOAM Darcy run; mask -> EnKF
out: ../out/quickstart-workflow
stages:
  frac:
    kind: fracsim
    config: ../cases/quickstart.yaml
    args: [--quiet]
  frac_figure:
    kind: command
    description: >-
      fracture pattern coloured by aperture; pore pressure and mean stress maps; wellbore
      pressure with breakdown marked; bond-break events as a microseismic map
    inputs:
      - "${stages.frac.out}/result.h5"
      - "${stages.frac.out}/summary.json"
      - ../fracsim/plot_fracsim.py
      - ../fracsim/plot_fields.py
    run:
      - [/usr/bin/python3, ../fracsim/plot_fracsim.py, "${stages.frac.out}", -o, "${out}/fractures.png"]
      - [/usr/bin/python3, ../fracsim/plot_fields.py, "${stages.frac.out}", -o, "${out}"]
    outputs: [fractures.png, fields.png, wellbore.png, events.png]
  map:
    kind: mapper
    config: ../cases/mapper/quickstart_map.yaml
    # The map file points at ../../out/quickstart/result.h5; here it reads the
    # fractures this workflow made.
    set:
      fractures.file: ${stages.frac.out}/result.h5
    inputs: ["${stages.frac.out}/result.h5"]
  map_figure:
    kind: command
    description: the mapped permeability and porosity with the fracture cells and the well
    inputs:
      - "${stages.map.out}/grid.h5"
      - "${stages.map.out}/openfoam/constant/wells"
      - ../mapper/plot_grid.py
    run: [/usr/bin/python3, ../mapper/plot_grid.py, "${stages.map.out}", -o, "${out}/grid.png"]
    outputs: [grid.png]
  darcy:
    kind: command
    description: the project's OpenFOAM solver on a copy of the mapped case
    inputs: ["${stages.map.out}/openfoam"]
    env: {WM_PROJECT_DIR: /usr/share/openfoam}
    run:
      - [cp, -r, "${stages.map.out}/openfoam", "${out}/case"]
      - ["${bin.fracpipeDarcyFoam}", -case, "${out}/case"]
    outputs: [case/postProcessing/wells.csv, case/postProcessing/balance.csv]
  darcy_figure:
    kind: command
    description: production rate, cumulative production and well pressure of the Darcy run
    inputs:
      - "${stages.darcy.out}/case/postProcessing/wells.csv"
      - "${stages.darcy.out}/case/postProcessing/balance.csv"
      - plot_production.py
    run: [/usr/bin/python3, plot_production.py, "${stages.darcy.out}/case", -o, "${out}/production.png"]
    outputs: [production.png]
  mask:
    kind: mapper
    description: the same fractures on the EnKF's 20 x 20 one-layer grid (its fracture mask)
    config: ../cases/mapper/quickstart_map.yaml
    set:
      fractures.file: ${stages.frac.out}/result.h5
      grid.nx: 20
      grid.ny: 20
      grid.nz: 1
      grid.dz: 1 m
      output.openfoam: false
      output.eclipse: false
    inputs: ["${stages.frac.out}/result.h5"]
  enkf:
    kind: assim
    description: EnKF with 20 members, hypotheses `mapped` (the mask) and `none`
    config: quickstart_assim.yaml
    set:
      hypotheses.0.mask: ${stages.mask.out}/grid.h5
    inputs: ["${stages.mask.out}/grid.h5"]
    args: [--quiet]
    # quickstart_assim.yaml has output.figures: true: assim runs assim/plot_assim.py into
    # enkf/figures/ (ln k before and after, ensemble fans against the observations).
