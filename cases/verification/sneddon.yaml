# Sneddon's pressurised crack (plane strain): a straight crack of half-length a = 20 m
# (20 mean particle diameters) in a 160 m square (8 a), internal pressure 1 MPa, no in-situ
# stress, no flow. Exact opening w(x) = (4 p / E') sqrt(a^2 - x^2).
# The edge particles are held at the exact infinite-medium displacement, so the sample
# behaves like the infinite plane; with rigid walls instead (domain.boundary: walls) the
# opening comes out ~8% small at 8 a and free edges make it ~15% large (measured; see
# docs/verification.md). The Poisson ratio search is off: the opening depends on E' only,
# which is matched exactly; the far field uses the lattice's measured Poisson ratio.
seed: 3
domain: {width: 160 m, height: 160 m, boundary: sneddon_far_field}
particles: {r_min: 0.4 m, r_max: 0.6 m}
rock:
  youngs_modulus: 40 GPa
  poisson_ratio: 0.2
  critical_strain: {mean: 1.0, sd: 0}   # unbreakable: pure elasticity
  critical_rotation: {mean: 10 rad, sd: 0 rad}
mechanics: {calibrate_poisson: false}
cracks:
  - {center: [80 m, 80 m], length: 40 m, angle: 0 deg, pressure: 1 MPa}
