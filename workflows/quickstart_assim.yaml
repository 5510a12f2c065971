# The EnKF stage of workflows/quickstart.yaml: a small synthetic history match on the
# 16 m x 16 m block of cases/quickstart.yaml, one layer of 20 x 20 cells (0.8 m).
# Hypothesis `mapped` takes its open-fracture cells from the mapper's fracture mask of the
# fractures fracsim made (the workflow sets hypotheses.0.mask to the `mask` stage's
# grid.h5); `none` assumes no fracture. The synthetic truth has the fracture where that
# mask puts the dominant (right-hand) fracture of cases/quickstart.yaml, cells (13,1)-(13,5),
# at 10 000 mD. The
# reservoir properties are the assimilation's own demonstration values (the ch7 case's
# 20 mD-like prior, not the 100 nD shale of the scene): this shows the chain running, not a
# calibrated study.
seed: 7
grid: {nx: 20, ny: 20, extent: [16 m, 16 m], thickness: 1 m, porosity: 0.2}
fluid: {viscosity: 1 cP, total_compressibility: 1e-5 1/psi}
prior: {ln_k_mean: 3, ln_k_sd: 0.2, range: 3 m}
initial_pressure: 3100 psi
wells:
  - {name: INJ, cell: "13,3", kind: injector, rate: 20 bbl/d}
  - {name: P1, cell: "3,17", kind: producer, bhp: 2900 psi}
  - {name: P2, cell: "18,17", kind: producer, bhp: 2900 psi}
  - {name: M1, cell: "13,9", kind: monitor}
  - {name: M2, cell: "17,4", kind: monitor}
observations: {pressure_sd: 10 psi, rate_sd: 1 bbl/d}
truth:
  enabled: true
  initial_pressure: 3000 psi
  seed: 1001
  open_cells: "13,1:5"
  open_permeability: 10000 mD
schedule: {interval: 10 min, cycles: 12, forecast_cycles: 6, steps_per_cycle: 1}
ensemble: {members: 20, min_member_fraction: 0.8}
model_error: {pressure_sd: 20 psi, ln_k_sd: 0.02}
covariance_method: {c1: 1, tau1: 5, c2: 0.5, tau2: 20}
queue: {kind: inline}
output: {ensemble_every: 6, figures: true}
hypotheses:
  - {name: mapped, mask: set-by-the-workflow.h5}
  - {name: none}
