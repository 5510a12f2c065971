# Seed section 7.4.1: single-phase 2D reservoir with an open and a sealed fracture,
# 20 x 20 blocks of 20 x 20 ft, ln k ~ N(3, 0.2^2) (mD), porosity 0.2; truth with the open
# fracture (10:18, 5) at 10 000 mD and the sealed one (2:12, 2) at 0.001 mD and 3000 psi;
# the biased model starts at 3100 psi without fractures. 100 daily data, then 100 days of
# forecast. ES-MDA (update.method: esmda, 4 assimilations, every member re-run from day 0 each time): 40 members, 30 + 30 days, two hypotheses, members inline.
seed: 7
grid:
  nx: 20
  ny: 20
  extent: [400 ft, 400 ft]
  thickness: 20 ft
  porosity: 0.2
fluid:
  viscosity: 1 cP
  total_compressibility: 1e-5 1/psi
prior:
  ln_k_mean: 3
  ln_k_sd: 0.2
  range: 100 ft
initial_pressure: 3100 psi
wells:
  - {name: W1, cell: "1,1", kind: injector, rate: 100 bbl/d}
  - {name: W2, cell: "5,15", kind: producer, bhp: 2900 psi}
  - {name: W3, cell: "15,5", kind: producer, bhp: 2900 psi}
  - {name: W4, cell: "20,20", kind: injector, rate: 100 bbl/d}
  - {name: W5, cell: "12,5", kind: monitor}
  - {name: W6, cell: "17,5", kind: monitor}
observations:
  pressure_sd: 10 psi
  rate_sd: 1 bbl/d
truth:
  enabled: true
  initial_pressure: 3000 psi
  seed: 1001
  open_cells: "10:18,5"
  open_permeability: 10000 mD
  sealed_cells: "2:12,2"
  sealed_permeability: 0.001 mD
schedule:
  interval: 1 d
  cycles: 30
  forecast_cycles: 30
  steps_per_cycle: 1
ensemble:
  members: 40
  min_member_fraction: 0.8
model_error:
  pressure_sd: 20 psi
  ln_k_sd: 0.02
covariance_method: {c1: 1, tau1: 5, c2: 0.5, tau2: 20}
queue:
  kind: inline
output:
  ensemble_every: 10
hypotheses:
  - {name: h1_true, open_cells: "10:18,5", sealed_cells: "2:12,2"}
  - {name: h2_up, open_cells: "10:18,6", sealed_cells: "2:12,2"}
update:
  method: esmda
  esmda_iterations: 4
  esmda_initial_pressure_sd: 100 psi
