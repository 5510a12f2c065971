# A 30 m x 30 m block of bonded discs under in-situ stress, with a
# pressurised pre-existing crack whose pressure ramps up until it propagates.
# Plan view: x = S_hmin direction, y = S_Hmax direction. The crack is cut along y,
# so it opens against S_hmin and grows along S_Hmax.
seed: 7
domain:
  width: 30 m
  height: 30 m
  thickness: 1 m
particles:
  r_min: 0.08 m
  r_max: 0.12 m
rock:
  youngs_modulus: 40 GPa
  poisson_ratio: 0.2
  critical_strain: {mean: 3.0e-4, sd: 3.0e-5}
  critical_rotation: {mean: 0.005 rad, sd: 0.0005 rad}
stress:
  s_hmin: 5 MPa
  s_hmax: 8 MPa
cracks:
  - center: [15 m, 15 m]
    length: 4 m
    angle: 90 deg
    pressure: 25 MPa
load:
  steps: 10
