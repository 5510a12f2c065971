# KGD, viscosity dominated, confined (docs/verification.md, NOT MET, not asserted): the
# 24 m block of kgd.yaml at 100 MPa closure stress with its notch filled at that stress
# before pumping (cracks[].fluid_pressure), 1000 cP at 0.026 m^3/s per m (K_m = 0.50).
# The confinement makes t_om = E'^2 mu' / S^3 = 0.021 s, so over the comparison window
# (l = 1.2-3 m, t = 0.19-0.5 s) the fluid should fill the crack nearly to its tip.
# Compare the net pressure p - S with p(0) = 0.546 (mu' E'^2 / t)^(1/3), the inlet opening
# (snapshots, less the in-situ strain) with w(0) = 1.13 (mu' Q0^3 t^2 / E')^(1/6) and the
# crack's half-length with l = 0.616 (E' Q0^3 t^4 / mu')^(1/6), mu' = 12 mu.
# failure_strain: induced keeps the unconfined toughness (total adds ~S sqrt(2 pi d)), but
# with fluid in the crack it breaks the notch's face bonds from about 3 E eps_c = 36 MPa,
# below the closure stress (Confinement.FilledNotchAtOrBelowItsClosureBreaksNoBond;
# fracsim warns): this scene records why the confined check cannot be made here.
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
mechanics: {calibrate_poisson: false, failure_strain: induced}
stress: {s_hmin: 100 MPa, s_hmax: 100 MPa}
# cavitation: false, as in kgd_viscous_hexagonal.yaml: the M-vertex holds the liquid in tension at
# the tip.
fluid: {cavitation: false, viscosity: 1000 cP, compressibility: 4.5e-10 1/Pa}
flow: {residual_aperture: 10 um}
cracks:
  - {center: [12 m, 12 m], length: 1.2 m, angle: 0 deg, pressure: 0 MPa, fluid_pressure: 100 MPa}
injection:
  - {at: [12 m, 12 m], rate: 0.026 m^3/s}
time: {end: 0.5 s, step: 1 ms, max_step: 5 ms}
output: {snapshot_every: 10}
