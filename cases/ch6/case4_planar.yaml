# Chapter 6, Table 6.1 Case 4: k = 100 nD, phi = 0.10, Shmin/SHmax = 0.9; model: planar
# (model 2: their planar orthogonal equivalent). Fractures: fracsim's run of case 4 (cases/ch6/dem.py; see README.md).
# Tables 6.2/6.3: 200 ft x 200 ft x 200 ft, top 9000 ft, kz = 0.1 kx, fracture porosity 30%,
# p_i 5500 psia, p_b 2800 psia, c_R 4e-6 1/psi @ 3550 psia, 42.1 API, 245 F, S_hc 84%, BHP 1000 psi.
# Resolution here: 40 x 40 x 2 cells (5 ft x 5 ft x 100 ft).
fractures:
  file: out/dem/case4/result.h5
  min_aperture: 20 um
  porosity: 0.3
grid: {nx: 40, ny: 40, nz: 2, extent: [200 ft, 200 ft], dz: 100 ft}
matrix:
  permeability: 100 nD
  kz_ratio: 0.1
  porosity: 0.10
  # The horizontal well's trace (row j = 21, y 100-105 ft): a high-permeability strip that
  # stands in for the lateral, since the mapper's producer completes one column only.
  layers:
    - {y_min: 100 ft, y_max: 105 ft, permeability: 1 D, porosity: 0.10}
# mapping.max_permeability: at fracsim's full resolution (RADIUS_SCALE=1) the zigzag cells
# reach 8e7 mD beside 0.4 mD ones and OPM Flow gives up at day 29 of 1 460; capped at 1e6 mD
# it runs in 10 s; at 10 303 discs the cap moves the recoveries by -0.02..+0.04 points (README.md).
mapping: {model: planar, max_permeability: 1e6 mD}
output: {openfoam: false, eclipse: true, case_name: CASE4_PLANAR}
black_oil: {top: 9000 ft, initial_pressure: 5500 psi, bubble_point: 2800 psi, api: 42.1,
            temperature_degF: 245, rock_compressibility: 4e-6 1/psi,
            rock_reference_pressure: 3550 psi, water_saturation: 0.16}
well: {bhp: 1000 psi, at: [102.5 ft, 102.5 ft]}
schedule: {steps: 20, step: 73 d}
