# Quickstart pipeline (issue 6): a small injection scene -> fractures -> mapped grid ->
# OpenFOAM Darcy run of the mapped case; and the fractures' mask on a coarse grid -> EnKF
# with a small ensemble (workflows/quickstart_assim.yaml).
#   build/workflows/workflow run workflows/quickstart.yaml
# Outputs under out/quickstart-workflow/ (relative to this file: ../out/...), one folder
# per stage, logs in logs/. A second run skips every stage that is up to date.
#
# The scene is cases/quickstart.yaml (16 m x 16 m, a cemented well with two perforation
# clusters; about 20-30 s), mapped by cases/mapper/quickstart_map.yaml (64 x 64 x 4 over
# the same 16 m). The figure stage draws the fracture pattern and the wellbore pressure.
description: injection scene -> fractures -> mapped grid -> OpenFOAM Darcy run; mask -> EnKF
out: ../out/quickstart-workflow
stages:
  frac:
    kind: fracsim
    config: ../cases/quickstart.yaml
    args: [--quiet]
  frac_figure:
    kind: command
    description: fracture pattern coloured by aperture, wellbore pressure with breakdown
    inputs: ["${stages.frac.out}/result.h5"]
    run:
      - [/usr/bin/python3, ../fracsim/plot_fracsim.py, "${stages.frac.out}", -o, "${out}/fractures.png"]
    outputs: [fractures.png]
  map:
    kind: mapper
    config: ../cases/mapper/quickstart_map.yaml
    # The map file points at ../../out/quickstart/result.h5; here it reads the
    # fractures this workflow made.
    set:
      fractures.file: ${stages.frac.out}/result.h5
    inputs: ["${stages.frac.out}/result.h5"]
  darcy:
    kind: command
    description: the project's OpenFOAM solver on a copy of the mapped case
    inputs: ["${stages.map.out}/openfoam"]
    env: {WM_PROJECT_DIR: /usr/share/openfoam}
    run:
      - [cp, -r, "${stages.map.out}/openfoam", "${out}/case"]
      - ["${bin.fracpipeDarcyFoam}", -case, "${out}/case"]
    outputs: [case/postProcessing/wells.csv, case/postProcessing/balance.csv]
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
