#pragma once
// Built-in forward model (DESIGN 5, first bullet): single-phase, slightly compressible
// Darcy flow on a Cartesian grid, the reference the OpenFOAM and OPM models are checked
// against. SI throughout (Pa, m, m^2, Pa s, 1/Pa, s, m^3/s).
//
//   V phi c_t dp/dt = sum_faces T/mu (p_nb - p) + sum_wells WI (p_w - p)      (per cell)
//
// linearised about the reference pressure (porosity is given there, c_t = rock + fluid),
// no gravity. Two-point fluxes with harmonic face transmissibilities, backward Euler,
// CHOLMOD: one symbolic analysis per model; one numeric factorisation per distinct time
// step and set of well controls (rate or BHP), reused while both stay unchanged. Wells
// are vertical, completed in one or more cells with Peaceman's (1983) index; a rate well
// has its flowing pressure as an unknown of the same symmetric system, so its rate splits
// between completions by the physics. Each step solves for the pressure increment from the
// residual in flux form (refined when needed), which keeps the per-step mass balance at
// round-off across large permeability contrasts.
#include <memory>
#include <string>
#include <vector>

#include "common/log.hpp"
#include "flow/grid.hpp"

namespace flow {

struct Fluid {
  double viscosity = 1e-3;              // mu (Pa s)
  double total_compressibility = 1e-9;  // c_t = c_rock + c_fluid (1/Pa), > 0
  // Pressure at which the grid's porosity (and the fluid volume) is given (Pa); the default
  // initial pressure. The linearised equation itself does not depend on it.
  double reference_pressure = 0;
};

// ---- kernels (pure functions, unit-tested by hand) ---------------------------------------

// k A / L of the face between two cells whose centres lie d1 and d2 from it, with
// permeabilities k1, k2 normal to the face: A / (d1/k1 + d2/k2), i.e. the harmonic mean of
// k over the two half-cells (m^3; divide by mu for m^3/(Pa s)). 0 when either k is 0.
double harmonic_transmissibility(double k1, double d1, double k2, double d2, double area);

// Geometric transmissibility (m^3) of the face between cell c and its neighbour in +axis
// (axis 0 = x, 1 = y, 2 = z). The neighbour must exist.
double face_transmissibility(const Grid& grid, int c, int axis);

// Peaceman's (1983) equivalent radius of a vertical well in a dx x dy cell, anisotropic
// form: r_eq = 0.28 sqrt(sqrt(ky/kx) dx^2 + sqrt(kx/ky) dy^2) / ((ky/kx)^1/4 + (kx/ky)^1/4).
// Isotropic square cells: 0.198 dx. kx, ky > 0.
double peaceman_radius(double kx, double ky, double dx, double dy);

// WI = 2 pi sqrt(kx ky) dz / (mu (ln(r_eq / r_w) + skin)) (m^3/(Pa s)): the rate into the
// cell is WI (p_w - p_cell). Throws std::invalid_argument when the denominator is not > 0
// (well radius too large for the cell, or skin too negative).
double peaceman_well_index(double kx, double ky, double dx, double dy, double dz, double rw,
                           double skin, double mu);

// ---- wells --------------------------------------------------------------------------------

enum class WellControl {
  kRate,  // prescribed rate (m^3/s at reservoir conditions; > 0 injection, < 0 production)
  kBhp,   // prescribed bottom-hole (flowing) pressure (Pa); the rate is computed
};

struct Completion {
  int i = 0, j = 0, k = 0;  // cell
  // WI (m^3/(Pa s)); 0 = Peaceman from the cell's kx, ky, dx, dy, dz and the well's radius
  // and skin. A given value also lets a well act as a boundary condition (e.g. WI = the
  // half-cell transmissibility 2 k A / (dx mu) puts p_w on the cell's face).
  double well_index = 0;
};

struct Well {
  std::string name;
  std::vector<Completion> completions;
  double radius = 0.1;  // r_w (m)
  double skin = 0;
  WellControl control = WellControl::kRate;
  double target = 0;  // rate (m^3/s) or BHP (Pa), by `control`
};

// ---- state and results --------------------------------------------------------------------

// What a restart needs (the EnKF edits `pressure` and continues from here).
struct State {
  double time = 0;                    // s
  std::vector<double> pressure;       // per cell (Pa), cell order of Grid::index
  std::vector<double> well_pressure;  // per well, flowing BHP (Pa); may be empty in set_state
};

struct WellStep {
  double rate = 0;  // m^3/s, > 0 injection; the target for rate wells
  double bhp = 0;   // Pa; the target for BHP wells
};

struct StepReport {
  double time = 0;  // at the end of the step (s)
  double dt = 0;
  std::vector<WellStep> wells;
  double accumulation = 0;        // sum V phi c_t (p^{n+1} - p^n) (m^3)
  double injected = 0;            // dt x sum of well rates (m^3)
  double mass_balance_error = 0;  // |accumulation - injected| / (sum |terms|), 0 when idle
  bool refactored = false;        // a numeric factorisation was done in this step
  int solves = 0;                 // triangular solves (1 + refinements)
};

// Per-step outputs of run().
struct Series {
  std::vector<double> time;                   // [step] (s), end of each step
  std::vector<std::vector<double>> pressure;  // [step][cell] (Pa), when kept
  std::vector<std::string> well_names;
  std::vector<std::vector<double>> rate;   // [well][step] (m^3/s)
  std::vector<std::vector<double>> bhp;    // [well][step] (Pa)
  std::vector<double> mass_balance_error;  // [step]
};

struct BuiltinOptions {
  // After the first solve, further solves against the residual in flux form while the
  // step's mass-balance error exceeds `refine_above`, at most `max_refinements`, stopping
  // early when a correction can no longer change the pressures. Measured: one solve holds
  // the balance near 1e-12 up to 1e8 contrasts, so refinement rarely runs. The floor of the
  // balance is the rounding of the stored (absolute) pressures: a BHP well with a very
  // large index (contrast 1e12) has its rate only to eps p / (p - p_w), ~1e-8 relative.
  int max_refinements = 2;
  double refine_above = 1e-12;
};

struct BuiltinStats {
  int analyses = 0;        // symbolic (once per model)
  int factorizations = 0;  // numeric
  long solves = 0;
  long steps = 0;
};

class BuiltinModel {
 public:
  // Validates everything (common::InputError with a key path such as
  // "wells[PROD].completions[0]" for: invalid grid, fluid, wells outside the grid or in a
  // cell of zero horizontal permeability without a given well index, duplicate names or
  // completions, non-finite targets) and does the symbolic analysis. Initial pressure:
  // the reference pressure everywhere, time 0.
  BuiltinModel(Grid grid, Fluid fluid, std::vector<Well> wells, BuiltinOptions options = {});
  ~BuiltinModel();
  BuiltinModel(BuiltinModel&&) noexcept;
  BuiltinModel& operator=(BuiltinModel&&) noexcept;

  const Grid& grid() const;
  const Fluid& fluid() const;
  const std::vector<Well>& wells() const;
  int find_well(const std::string& name) const;  // -1 when absent
  // WI of each completion of well w (m^3/(Pa s)), as used.
  const std::vector<double>& well_indices(int w) const;

  const State& state() const;
  // Restart: continue from `s` (time, cell pressures, and well pressures when given; an
  // empty well_pressure means "take them from the cells"). Throws std::invalid_argument on
  // wrong sizes or non-finite values. A run from the state of another run continues it
  // exactly.
  void set_state(const State& s);
  void set_uniform_pressure(double p, double time = 0);

  // Change a well's control between steps (schedule). Switching rate <-> BHP refactors at
  // the next step; a new target of the same kind does not.
  void set_control(int well, WellControl control, double target);

  // One backward-Euler step of length dt > 0 (std::invalid_argument otherwise).
  StepReport step(double dt);
  // Steps of the given lengths; keeps the cell pressures of every step when asked.
  Series run(const std::vector<double>& dts, bool keep_pressures = true);

  // Fluid volume in place at reference conditions, sum V phi (1 + c_t (p - p_ref)) (m^3).
  double fluid_in_place() const;
  const BuiltinStats& stats() const;
  // Seconds spent in "analyse", "assemble", "factorize", "solve", "residual".
  const common::PhaseTimer& timer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace flow
