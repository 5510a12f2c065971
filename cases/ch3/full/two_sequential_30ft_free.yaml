# Chapter 3: two clusters 30 ft apart pumped one after the other, free treatment of the first fracture after shut-in (section 3.1.2)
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
stress: {s_hmin: 43.2 MPa, s_hmax: 48 MPa}
fluid: {viscosity: 10 cP}
flow: {residual_aperture: 10 um}
wells:
  - name: W
    from: [10 ft, 0.6 ft]
    to: [190 ft, 0.6 ft]
    completion: cemented
    shut_in: free
    rate_split: pressure
    clusters:
      - {at: [115 ft, 0.6 ft], stage: 0}
      - {at: [85 ft, 0.6 ft], stage: 1}
    stages:
      - {start: 0 s, end: 120 s, rate: 50 bbl/min}
      - {start: 150 s, end: 270 s, rate: 50 bbl/min}
time: {end: 270 s, step: 0.5 s, max_step: 5 s, stop_at_boundary: true}
output: {snapshot_every: 10}
