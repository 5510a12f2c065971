# KGD, viscosity dominated (issue 3, DESIGN 7), on the regular lattice of
# cases/verification/kgd_hexagonal.yaml (equal discs of radius 0.1 m in rows along x, the
# notch a0 = 0.6 m and the source at the centre, midway between two rows): 1000 cP at
# 0.026 m^3/s per m, so K_m = K' (E'^3 mu' Q0)^(-1/4) = 0.45 with the lattice's K_Ic of
# 9.67 MPa m^0.5 (below 1: the viscous M-vertex; K' = 4 sqrt(2/pi) K_Ic, mu' = 12 mu).
# Compared with l = 0.616 (E' Q0^3 t^4 / mu')^(1/6), w(0) = 1.13 (mu' Q0^3 t^2 / E')^(1/6)
# and p(0) = 0.546 (mu' E'^2 / t)^(1/3) over 2 a0 <= l <= W / 8 (tests/fracsim/
# verification_kgd.cpp, docs/verification.md).
# stress: 30 MPa along the crack (s_hmin is along x), none across it, so the pressure is the
# net pressure. Unconfined, the early net pressure (over 100 MPa while the fluid first
# forces the 10 um notch open) broke branches across the notch near the inlet (measured: 385
# of 511 breaks more than 0.3 m off the notch line); the compression along the crack (a
# T-stress, which leaves the mode I stress intensity as it is) keeps every break on the line.
# With the total-strain criterion it also precompresses the horizontal bonds that broke in
# those branches (-0.97 S / E) and, less, the diagonal bonds at the tip (about -0.1 S / E, a
# quarter of the critical strain: the toughness under this stress is up to about a quarter
# above the unconfined 9.67, K_m 0.45-0.56).
seed: 3
domain: {width: 24 m, height: 24 m, thickness: 1 m, boundary: walls}
particles: {r_min: 0.1 m, r_max: 0.1 m, layout: hexagonal}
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
# describe (measured, 2026-12-21: the broken bonds then run 79-117% beyond l, the net
# pressure's worst error 22.5% against 6.1% without).
fluid: {viscosity: 1000 cP, compressibility: 4.5e-10 1/Pa, cavitation: false}
flow: {residual_aperture: 10 um}
cracks:
  - {center: [12 m, 12 m], length: 1.2 m, angle: 0 deg, pressure: 0 MPa}
injection:
  - {at: [12 m, 12 m], rate: 0.026 m^3/s}
time: {end: 0.7 s, step: 1 ms, max_step: 5 ms}
output: {snapshot_every: 5}
