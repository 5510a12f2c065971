# The KGD scene of cases/verification/kgd.yaml at half the size, for the accuracy-vs-cost
# runs (issue 3 benchmark): a 12 m square (3709 particles), notch half-length a0 = 0.4 m
# (2 mean diameters), compared over 2 a0 <= a <= W/8 = 1.5 m; about 20 s a run. The knobs
# varied from here: mechanics.bonds_per_solve 4, 16; flow.coupling.max_iterations 5;
# flow.coupling.tolerance 1e-2; time.max_step 20 s; reference: tolerance 1e-6, 100
# iterations, max_step 1 s (docs/verification.md, section KGD).
seed: 3
domain: {width: 12 m, height: 12 m, thickness: 1 m, boundary: walls}
particles: {r_min: 0.08 m, r_max: 0.12 m}
rock:
  youngs_modulus: 40 GPa
  poisson_ratio: 0.2
  permeability: 1 nD
  porosity: 0.1
  critical_strain: {mean: 3.0e-4, sd: 0}
  critical_rotation: {mean: 0.005 rad, sd: 0 rad}
mechanics: {calibrate_poisson: false}
fluid: {viscosity: 0.1 cP, compressibility: 4.5e-10 1/Pa}
flow: {residual_aperture: 10 um}
cracks:
  - {center: [6 m, 6 m], length: 0.8 m, angle: 0 deg, pressure: 0 MPa}
injection:
  - {at: [6 m, 6 m], rate: 1.0e-5 m^3/s}
time: {end: 200 s, step: 1 s, max_step: 5 s}
output: {snapshot_every: 0}
