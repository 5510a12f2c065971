# Map the fractures of cases/injection_small.yaml (12 m x 12 m plan view, 1 m thick) onto a
# 60 x 60 grid extruded over 4 layers, and write an OpenFOAM case and an Eclipse deck.
#   build/fracsim/fracsim run cases/injection_small.yaml --out out/injection_small
#   build/mapper/mapper run cases/mapper/quickstart_map.yaml --out out/quickstart_map
fractures:
  file: ../../out/injection_small/result.h5
  min_aperture: 10 um        # the scene's residual aperture
  porosity: 0.3              # Table 6.2
grid: {nx: 60, ny: 60, nz: 4, extent: [12 m, 12 m], dz: 0.25 m}
matrix: {permeability: 100 nD, kz_ratio: 0.1, porosity: 0.1}
mapping: {model: zigzag}
output: {openfoam: true, eclipse: true, case_name: QUICKSTART}
black_oil: {top: 9000 ft, initial_pressure: 5500 psi, bubble_point: 2800 psi, api: 42.1,
            temperature_degF: 245, rock_compressibility: 4e-6 1/psi}
well: {bhp: 1000 psi}
schedule: {steps: 6, step: 30 d}
