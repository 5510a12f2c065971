#pragma once
// Quasi-static mechanics of the bonded-disc lattice (DESIGN 3.2-3.3): the model state and
// two interchangeable equilibrium solvers, `direct` (CHOLMOD factor with rank-k
// updates/downdates) and `relaxation` (the seed's damped pseudo-dynamics, the reference).
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "fracsim/beam.hpp"
#include "fracsim/packing.hpp"

namespace fracsim {

enum class BondState : std::uint8_t { kIntact = 0, kBroken = 1, kNatural = 2 };

// Calibrated lattice constants. Beam width w = width_factor (r_i + r_j) (seed eq. 2.6).
struct MechParams {
  double beam_E = 1.0;                  // beam Young's modulus (Pa), set by calibration
  double shear_ratio = 0.5;             // G_b / E_b: controls the lattice's Poisson ratio
  double width_factor = 1.0;            // w / (r_i + r_j)
  double wall_stiffness_factor = 10.0;  // wall spring = factor x mean bond kn
  // Weak spring to ground on every dof, relative to the mean bond kn (rotations scaled by
  // r^2). Keeps K positive definite when particles or islands float free (DESIGN 3.2).
  double anchor_factor = 1e-9;
};

// Four frictionless walls on the container (seed eqs. 2.20-2.24). Displacements are
// inward positive: left, right, bottom, top.
struct Walls {
  bool enabled = true;
  std::array<double, 4> displacement{0, 0, 0, 0};
};

enum Wall { kLeft = 0, kRight = 1, kBottom = 2, kTop = 3 };

// A stiff bilateral spring holding one dof at a prescribed displacement (Dirichlet
// condition by penalty), e.g. the exact far field of a verification problem.
struct Tether {
  int dof = 0;
  double target = 0;
  double stiffness = 0;
};

class Model {
 public:
  Model(const Packing& packing, const MechParams& params);

  const Packing& packing() const { return *packing_; }
  int particles() const { return static_cast<int>(packing_->size()); }
  int dofs() const { return 3 * particles(); }
  int bonds() const { return static_cast<int>(packing_->bonds.size()); }
  const MechParams& params() const { return params_; }
  // Rescales every stiffness (beams, walls, anchor) to a new beam modulus.
  void set_beam_modulus(double E);
  void set_shear_ratio(double ratio);

  // Per-bond geometry (reference unit vector i -> j) and section.
  double nx(int b) const { return nx_[b]; }
  double ny(int b) const { return ny_[b]; }
  const BeamSection& section(int b) const { return sections_[b]; }
  double mean_kn() const { return mean_kn_; }
  double wall_stiffness() const { return params_.wall_stiffness_factor * mean_kn_; }
  double anchor(int dof) const;
  Dofs6 bond_dofs(int b, const Eigen::VectorXd& u) const;

  // Mutable state.
  std::vector<BondState> state;
  std::vector<double> break_time;       // -1 while intact; time of breaking
  std::vector<std::int8_t> break_mode;  // -1 intact, 0 tensile, 1 shear, 2 pre-existing
  Walls walls;
  Eigen::VectorXd f_ext;  // applied forces on every dof (fluid, crack pressure)
  // Broken pairs push back when closer than their stress-free length; off until the first
  // bond is broken, so an intact rock does no contact search (DESIGN 3.7).
  bool contacts_enabled = false;
  std::vector<Tether> tethers;  // the direct solver refactors when their number changes
  // Displacement the failure criterion measures from (mechanics.failure_strain: induced:
  // the in-situ state); empty: from the stress-free packing.
  Eigen::VectorXd failure_reference;
  // The bond's six dofs as the failure criterion sees them (u - failure_reference).
  Dofs6 failure_dofs(int b, const Eigen::VectorXd& u) const;

  // The container the walls sit on (default: the packing's bounding box). Recomputes the
  // wall contact candidates.
  void set_container(const Box& box);
  const Box& container() const { return box_; }
  // Wall contact candidates: particles whose initial gap to wall w is below r_max.
  const std::vector<int>& wall_candidates(int w) const { return wall_cand_[w]; }
  double wall_gap0(int w, int k) const { return wall_gap0_[w][k]; }  // clipped at 0
  // Penetration of candidate k into wall w at displacement u (positive = overlapping).
  double wall_penetration(int w, int k, const Eigen::VectorXd& u) const;
  static std::array<double, 2> wall_normal(int w);  // inward unit normal

 private:
  const Packing* packing_;
  MechParams params_;
  std::vector<double> nx_, ny_;
  std::vector<BeamSection> sections_;
  double mean_kn_ = 0;
  Box box_;
  std::array<std::vector<int>, 4> wall_cand_;
  std::array<std::vector<double>, 4> wall_gap0_;
};

// Net force on every dof at displacement u: applied + wall + contact - beam internal forces,
// with walls and contacts evaluated unilaterally at u. Zero at equilibrium. Also returns
// the norm of the applied loads (external plus wall reactions) for relative residuals.
Eigen::VectorXd residual(const Model& m, const Eigen::VectorXd& u, double* load_norm = nullptr);
double relative_residual(const Model& m, const Eigen::VectorXd& u);
// Mean stress 0.5 tr(sigma) of every particle (Pa, tension positive) from the forces its
// bonds and contacts carry at u: sigma_i = (1 / A_i) sum_c x_c (x) f_c, with x_c the branch
// vector from the centre to the contact point and A_i = pi r_i^2 / (1 - porosity) the
// particle's share of the packing's area. Wall and fluid forces are not included (they act
// on the boundary of the particle's cell, not through a bond).
std::vector<double> particle_mean_stress(const Model& m, const Eigen::VectorXd& u);
// Sum of wall reaction forces (N per unit thickness, pushing inward positive) per wall.
std::array<double, 4> wall_forces(const Model& m, const Eigen::VectorXd& u);

struct SolveStats {
  double residual = 0;      // relative residual at exit
  long iterations = 0;      // relaxation sweeps or active-set passes
  long updates = 0;         // rank-k updates applied (direct)
  bool refactored = false;  // a fresh factorisation was done
  bool converged = true;
  long line_searches = 0;  // active-set passes cut by the line search (direct)
};

class MechanicsSolver {
 public:
  virtual ~MechanicsSolver() = default;
  virtual std::string name() const = 0;
  // Brings u to equilibrium for the model's current state (bonds, walls, loads), starting
  // from u. Structural changes since the last call (broken bonds) are picked up here.
  virtual SolveStats solve(const Model& m, Eigen::VectorXd& u) = 0;
};

struct DirectOptions {
  int max_active_set_passes = 100;
  long refactor_every = 0;  // refactor after this many updates (0: never)
};
struct RelaxationOptions {
  double tolerance = 1e-8;  // relative residual
  long max_sweeps = 2000000;
  double damping = -1;  // per-sweep damping in (0, 1); <= 0: adaptive (Rayleigh quotient)
  int check_every = 10;
};

std::unique_ptr<MechanicsSolver> make_direct_solver(const DirectOptions& o = {});
std::unique_ptr<MechanicsSolver> make_relaxation_solver(const RelaxationOptions& o = {});

// One broken bond: the simulator's microseismic event.
struct Event {
  double time = 0, x = 0, y = 0;
  int bond = -1;
  int mode = 0;       // 0 tensile, 1 shear
  double energy = 0;  // elastic energy the bond held when it broke (J per unit thickness)
  double tau = 0;
};

struct BreakOptions {
  int bonds_per_solve = 1;  // the seed's one bond at a time
  // With more than one bond per solve, the bonds of one batch lie at least this many of
  // their mean lengths apart (midpoint to midpoint), worst first: a break unloads and
  // overloads its neighbours, so two bonds of one tip still break one solve apart, while
  // bonds at separate tips break in the same solve.
  double batch_separation = 4.0;
  long max_breaks = 1000000;  // per call, a guard against runaway failure
  // Called after each batch of breaks, before the next solve: loads that depend on the
  // bond states (fluid forces, which pieces are loose) are refreshed here.
  std::function<void()> after_breaks;
  // Asked before each batch: true stops the call there (BreakStats::stopped), its breaks so
  // far kept, for the caller to roll back (a signal to stop the run: a kept burst's round
  // of 51 breaks took about 40 s at full resolution, each break a re-solve).
  std::function<bool()> should_stop;
};
struct BreakStats {
  long breaks = 0, solves = 0;
  double max_tau = 0;  // largest failure index left at exit (<= 1 when done)
  SolveStats last;
  bool hit_limit = false;
  bool stopped = false;  // BreakOptions::should_stop said so
};

// Equilibrate, break the worst bond(s) above tau = 1, re-solve, until none exceeds
// (DESIGN 3.3). Appends one Event per break.
BreakStats equilibrate_and_break(Model& m, MechanicsSolver& solver, Eigen::VectorXd& u, double time,
                                 const BreakOptions& o, std::vector<Event>& events);

// Failure index of every intact bond at u (0 for broken ones).
std::vector<double> failure_indices(const Model& m, const Eigen::VectorXd& u);

}  // namespace fracsim
