# Quickstart pipeline (issue 6): a small injection scene -> fractures -> mapped grid ->
# OpenFOAM Darcy run of the mapped case.
#   build/workflows/workflow run workflows/quickstart.yaml
# Outputs under out/quickstart-workflow/ (relative to this file: ../out/...), one folder
# per stage, logs in logs/. A second run skips every stage that is up to date.
#
# The scene is cases/injection_small.yaml, the one cases/mapper/quickstart_map.yaml was
# made for (12 m x 12 m plan view, 10 um residual aperture). cases/quickstart.yaml is a
# 30 m x 30 m dry pressurised-crack scene that the map's 12 m grid does not cover.
description: injection scene -> fractures -> mapped grid -> OpenFOAM Darcy run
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
  # TODO (issue 6, deliverable 2): the EnKF stage with a small ensemble, once `assim run`
  # exists (assim/ is being written). It will look like:
  #   assim:
  #     kind: assim
  #     config: ../cases/assim/quickstart.yaml     (does not exist yet)
  #     set: {...: ${stages.map.out}/openfoam}
  #     inputs: ["${stages.map.out}/openfoam"]
