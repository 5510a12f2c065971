# Sneddon's pressurised crack (plane strain): a straight crack of half-length a = 20 m
# (20 mean particle diameters) in a 240 m square (12 a: far from the walls), internal
# pressure 1 MPa, no in-situ stress, no flow. Exact opening w(x) = (4 p / E') sqrt(a^2 - x^2).
# The Poisson ratio search is off: the opening depends on E' only, which is matched exactly.
seed: 3
domain: {width: 240 m, height: 240 m}
particles: {r_min: 0.4 m, r_max: 0.6 m}
rock:
  youngs_modulus: 40 GPa
  poisson_ratio: 0.2
  critical_strain: {mean: 1.0, sd: 0}   # unbreakable: pure elasticity
  critical_rotation: {mean: 10 rad, sd: 0 rad}
mechanics: {calibrate_poisson: false}
cracks:
  - {center: [120 m, 120 m], length: 40 m, angle: 0 deg, pressure: 1 MPa}
