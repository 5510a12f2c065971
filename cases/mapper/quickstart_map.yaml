# Map the fractures of cases/quickstart.yaml (16 m x 16 m plan view, 1 m thick, a well with
# two clusters) onto a 64 x 64 grid extruded over 4 layers, and write an OpenFOAM case and
# an Eclipse deck. (Any scene inside 16 m x 16 m maps too, e.g. cases/injection_small.yaml.)
#   build/fracsim/fracsim run cases/quickstart.yaml --out out/quickstart
#   build/mapper/mapper run cases/mapper/quickstart_map.yaml --out out/quickstart_map
fractures:
  file: ../../out/quickstart/result.h5
  min_aperture: 10 um        # the scene's residual aperture
  porosity: 0.3              # Table 6.2
grid: {nx: 64, ny: 64, nz: 4, extent: [16 m, 16 m], dz: 0.25 m}
matrix: {permeability: 100 nD, kz_ratio: 0.1, porosity: 0.1}
mapping: {model: zigzag}
output: {openfoam: true, eclipse: true, case_name: QUICKSTART}
black_oil: {top: 9000 ft, initial_pressure: 5500 psi, bubble_point: 2800 psi, api: 42.1,
            temperature_degF: 245, rock_compressibility: 4e-6 1/psi}
well: {bhp: 1000 psi}
schedule: {steps: 6, step: 30 d}
