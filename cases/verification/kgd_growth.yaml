# Growth toughness K_R of the lattice by its own test (issue 3): the toughness a crack shows
# while it grows through the random packing, for the toughness-dominated KGD check
# (tests/fracsim/verification_kgd_slow.cpp, cases/verification/kgd_seeds.py --growth).
# Dry, no flow lattice. The block, packing, rock and notch of cases/verification/kgd.yaml
# (24 m square with walls, a0 = 0.6 m notch of cut bonds at the centre, the same seed gives
# the same discs and bonds), but the notch faces carry a pressure ramped from 0 to
# `pressure` in `load.steps` steps (0.05 MPa a step) and the grown crack carries none. Such
# a crack grows stably: its stress intensity at half-length a is
# K = 2 p sqrt(a / pi) asin(a0 / a) (LEFM, a crack of half-length a loaded over |x| < a0),
# which falls as a grows at fixed p, so after each advance the crack arrests and the
# pressure has to rise again. K at each advance (p of the load step that broke, a before it)
# is the growth toughness at that a. The notch test (cases/verification/kic.yaml) measures
# the initiation toughness of a straight cut instead: 10.8 MPa m^0.5, against 12.4 on
# average in growth over 1.2 <= a <= 3 m (docs/verification.md).
seed: 3
domain: {width: 24 m, height: 24 m, boundary: walls}
particles: {r_min: 0.08 m, r_max: 0.12 m}
rock:
  youngs_modulus: 40 GPa
  poisson_ratio: 0.2
  critical_strain: {mean: 3.0e-4, sd: 0}
  critical_rotation: {mean: 0.005 rad, sd: 0 rad}
mechanics: {calibrate_poisson: false}
cracks:
  - {center: [12 m, 12 m], length: 1.2 m, angle: 0 deg, pressure: 40 MPa}
load: {steps: 800}
output: {snapshot_every: 0}
