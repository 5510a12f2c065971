# KGD, viscosity dominated (issue 3, DESIGN 7), on the random packing (the default layout):
# cases/verification/kgd_viscous_hexagonal.yaml with the discs of cases/verification/kgd.yaml
# (radii 0.08-0.12 m). 1000 cP at 0.026 m^3/s per m: K_m = K' (E'^3 mu' Q0)^(-1/4) = 0.57
# with the packing's growth toughness 12.40 MPa m^0.5 (cases/verification/kgd_growth.yaml;
# below 1: the viscous M-vertex). Compared with l = 0.616 (E' Q0^3 t^4 / mu')^(1/6),
# w(0) = 1.13 (mu' Q0^3 t^2 / E')^(1/6) and p(0) = 0.546 (mu' E'^2 / t)^(1/3) over
# 2 a0 <= l <= W / 8, as the mean over ten packings (seeds 3-12), by
# tests/fracsim/verification_kgd_slow.cpp (KGD.ViscosityDominatedOverPackings; docs/
# verification.md). l is the fluid-filled half-length: the broken bonds spread beyond it in
# wings of damage (the net pressure in the window is 1.4-2.3 times the bonds' tensile
# strength E eps_c = 12 MPa).
# stress: 30 MPa along the crack, none across it (the pressure is the net pressure), as on
# the regular lattice. On this packing it also breaks a few bonds at the start, anywhere in
# the block (7 for seed 3: the compression along x stretches the bonds near y by Poisson's
# ratio, to about half their critical strain, and the packing's scatter does the rest).
seed: 3
domain: {width: 24 m, height: 24 m, thickness: 1 m, boundary: walls}
particles: {r_min: 0.08 m, r_max: 0.12 m}
rock:
  youngs_modulus: 40 GPa
  poisson_ratio: 0.2
  permeability: 1 nD
  porosity: 0.1
  critical_strain: {mean: 3.0e-4, sd: 0}
  critical_rotation: {mean: 0.005 rad, sd: 0 rad}
mechanics: {calibrate_poisson: false}
stress: {s_hmin: 30 MPa, s_hmax: 0 MPa}
# cavitation: false: the zero-toughness M-vertex has the fluid at the tip, its net pressure
# falling to -inf (logarithmically) there: a liquid in tension. With fluid.cavitation (the
# default, at 0) this unconfined crack grows a fluid lag instead, which the formulas do not
# describe (measured 2026-12-21, seed 3 of this scene: 177 breaks instead of 272, net pressure
# -14.5% to +26.7% against +0.9% to +23.7% without; on the regular lattice the broken bonds
# ran 79-117% beyond l).
fluid: {viscosity: 1000 cP, compressibility: 4.5e-10 1/Pa, cavitation: false}
flow: {residual_aperture: 10 um}
cracks:
  - {center: [12 m, 12 m], length: 1.2 m, angle: 0 deg, pressure: 0 MPa}
injection:
  - {at: [12 m, 12 m], rate: 0.026 m^3/s}
time: {end: 0.7 s, step: 1 ms, max_step: 5 ms}
output: {snapshot_every: 5}
