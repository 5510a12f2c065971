# Injection into a small block (experimental coupled flow-mechanics, issue 3 in progress):
# fluid is pumped into the pore at the centre of a 12 m x 12 m block under in-situ stress;
# the pressure builds until bonds break, then the crack takes the fluid.
seed: 7
domain: {width: 12 m, height: 12 m, thickness: 1 m}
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
injection:
  - {at: [6 m, 6 m], rate: 1.0e-5 m^3/s}
time: {end: 20 s, step: 0.1 s, max_step: 1 s}
output: {snapshot_every: 0}
