#pragma once
// Writers of the mapper's views and simulator inputs: XDMF index of grid.h5, an Eclipse
// black-oil deck for OPM Flow, an OpenFOAM case for the project's solver.
#include <string>
#include <vector>

#include "flow/grid.hpp"

namespace mapper {

// DIR/grid.xdmf for grid.h5 beside it (3DCoRectMesh, cell data kx, ky, kz, porosity,
// fracture). A 2D map is one layer thick.
std::string grid_xdmf(const flow::Grid& g, const std::string& h5_name = "grid.h5");

struct WellSpec {
  std::string name = "PROD";
  double x = 0, y = 0;  // m
  double bhp = 0;       // flowing bottom-hole pressure (Pa)
  double radius = 0.1;  // m
};

// Black-oil inputs (seed Table 6.3). SI here; the deck is written in FIELD units.
struct BlackOil {
  double top = 9000 * 0.3048;                 // depth of the grid top (m)
  double initial_pressure = 5500 * 6894.757;  // Pa, at the top
  double bubble_point = 2800 * 6894.757;      // Pa
  double api = 42.1;
  double gas_gravity = 0.7;                       // air = 1
  double temperature_degF = 245;                  // reservoir temperature
  double rock_compressibility = 4e-6 / 6894.757;  // 1/Pa
  double rock_reference_pressure = 3550 * 6894.757;
  double water_saturation = 0.16;  // connate; initial HC saturation 84% (Table 6.3)
};

struct Schedule {
  int steps = 12;
  double step = 30 * 86400.0;  // s
};

// Standing (1947) solution GOR (scf/stb) and oil FVF (rb/stb), Beggs-Robinson (1975) live
// oil viscosity (cP), for p in psia at temperature T (degF). Pure, unit-tested.
double standing_rs(double p_psia, double api, double gas_gravity, double t_degF);
double standing_bo(double rs_scf_stb, double api, double gas_gravity, double t_degF);
double beggs_robinson_viscosity(double rs_scf_stb, double api, double t_degF);

// The whole deck text (RUNSPEC .. SCHEDULE) for CASE; cells in Eclipse order (I fastest,
// K = 1 the top layer, i.e. the grid's highest z).
std::string eclipse_deck(const flow::Grid& g, const BlackOil& b, const WellSpec& w,
                         const Schedule& s, const std::string& title);

}  // namespace mapper
