# Quickstart pipeline (issue 6): a small injection scene -> fractures -> mapped grid ->
# OpenFOAM Darcy run of the mapped case; and the fractures' mask on a coarse grid -> EnKF
# with a small ensemble (workflows/quickstart_assim.yaml).
#   build/workflows/workflow run workflows/quickstart.yaml
# Outputs under out/quickstart-workflow/ (relative to this file: ../out/...), one folder
# per stage, logs in logs/. A second run skips every stage that is up to date.
#
# The scene is cases/injection_small.yaml, the one cases/mapper/quickstart_map.yaml was
# made for (12 m x 12 m plan view, 10 um residual aperture; about 2 s). cases/quickstart.yaml
# (16 m x 16 m, two perforation clusters, about 20 s) is larger than the map's 12 m grid.
description: injection scene -> fractures -> mapped grid -> OpenFOAM Darcy run; mask -> EnKF
out: ../out/quickstart-workflow
stages:
  frac:
    kind: fracsim
    config: ../cases/injection_small.yaml
    args: [--quiet]
  map:
    kind: mapper
    config: ../cases/mapper/quickstart_map.yaml
    # The map file points at ../../out/injection_small/result.h5; here it reads the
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
