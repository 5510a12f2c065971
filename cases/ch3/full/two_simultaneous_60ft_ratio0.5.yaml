# Chapter 3: two clusters 60 ft apart pumped together, S_hmin/S_Hmax = 0.5 (section 3.1.1, Table 3.1)
# (full resolution; written by cases/ch3/make_scenes.py)
seed: 11
domain: {width: 200 ft, height: 200 ft, thickness: 100 ft, intact_margin: 4 ft}
particles: {r_min: 0.4 ft, r_max: 0.6 ft}
rock:
  youngs_modulus: 40 GPa
  poisson_ratio: 0.269
  permeability: 100 nD
  porosity: 0.1
  critical_strain: {mean: 0.0003, sd: 3e-05}
  critical_rotation: {mean: 0.005 rad, sd: 0.0005 rad}
stress: {s_hmin: 24 MPa, s_hmax: 48 MPa}
fluid: {viscosity: 10 cP}
flow: {residual_aperture: 10 um}
wells:
  - name: W
    from: [10 ft, 0.6 ft]
    to: [190 ft, 0.6 ft]
    completion: cemented
    shut_in: free
    rate_split: equal
    clusters:
      - {at: [70 ft, 0.6 ft], stage: 0}
      - {at: [130 ft, 0.6 ft], stage: 0}
    stages:
      - {start: 0 s, end: 180 s, rate: 50 bbl/min}
time: {end: 180 s, step: 0.5 s, max_step: 5 s, stop_at_boundary: true}
output: {snapshot_every: 10}
