# Quickstart: hydraulic fracturing from a cemented horizontal well (plan view, 16 m x 16 m,
# 1 m thick, about 6 600 bonded discs). x is the S_hmin direction, y the S_Hmax direction;
# the well runs along x, so fractures from its two perforation clusters open against S_hmin
# and grow along S_Hmax. One stage pumps into both clusters through one wellbore pressure:
# how the rate splits between them comes out of the solve (their stress shadows compete).
#   build/fracsim/fracsim run cases/quickstart.yaml --out out/quickstart     (~20 s)
seed: 7
domain: {width: 16 m, height: 16 m, thickness: 1 m}
particles: {r_min: 0.08 m, r_max: 0.12 m}
rock:
  youngs_modulus: 40 GPa
  poisson_ratio: 0.2
  permeability: 100 nD
  porosity: 0.1
  critical_strain: {mean: 3.0e-4, sd: 3.0e-5}
  critical_rotation: {mean: 0.005 rad, sd: 0.0005 rad}
stress: {s_hmin: 5 MPa, s_hmax: 8 MPa}
fluid: {viscosity: 10 cP}
flow: {residual_aperture: 10 um}
wells:
  - name: W1
    from: [2 m, 3 m]
    to: [14 m, 3 m]
    completion: cemented
    perforation_length: 1.5 m
    clusters:
      - {at: [6 m, 3 m]}
      - {at: [10 m, 3 m]}
    stages:
      - {start: 0 s, end: 40 s, rate: 2.0e-4 m^3/s}
time: {end: 40 s, step: 0.1 s, max_step: 1 s}
output: {snapshot_every: 5}
