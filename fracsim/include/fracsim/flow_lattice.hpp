#pragma once
// Conjugate flow lattice (DESIGN 3.4, seed 2.4.2-2.4.3): the Delaunay triangulation of the
// particle centres. Each finite triangle is a pore (flow node), each interior edge a
// throat between the two pores that share it; the edge is the particle pair (i, j), with
// or without a bond. Edges on the convex hull are no-flow boundaries. Single-phase,
// slightly compressible flow, backward Euler, solved with CHOLMOD (symbolic analysis once,
// numeric refactorisation or rank-1 updates when conductances change).
//
// Not yet coupled to the mechanics: the caller sets apertures (from the opening of the
// pairs) and reads fluid forces (fluid_forces) to add to Model::f_ext.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "fracsim/packing.hpp"

namespace fracsim {

struct FlowParams {
  double viscosity = 1e-3;                 // mu (Pa s)
  double thickness = 1.0;                  // h, out of plane (m)
  double fluid_compressibility = 4.5e-10;  // c_f (1/Pa)
  double rock_compressibility = 0.0;       // c_R (1/Pa); c_t = c_f + c_R (seed 2.35-2.37)
  double porosity = 0.1;                   // default matrix porosity of every pore
  double permeability = 1e-15;             // default matrix permeability of every throat (m^2)
  double residual_aperture = 0.0;          // added to the aperture of every open throat (m)
  // Cavitation (a fluid lag): the liquid cannot be pulled below cavitation_pressure (gauge,
  // like every pressure here: 0 is the initial pore pressure). A pore whose volume grows
  // faster than fluid reaches it stays at that pressure and keeps the rest of its volume
  // unfilled (FlowSolver::cavity); inflow fills it first. Off: the liquid takes any tension.
  bool cavitation = false;
  double cavitation_pressure = 0.0;  // Pa
};

struct Pore {
  std::array<int, 3> v{};  // particle indices, counter-clockwise
  double cx = 0, cy = 0;   // centroid (m)
  double area = 0;         // m^2
};

// Interior edge (i, j) shared by pores a and b.
struct Throat {
  int a = -1, b = -1;     // pores, a < b
  int i = -1, j = -1;     // particles, i < j
  int bond = -1;          // index into Packing::bonds, -1 when the pair is not bonded
  double length = 0;      // edge length |x_j - x_i| (m): the Darcy face is length x h
  double distance = 0;    // centroid distance |c_b - c_a| (m)
  double nx = 0, ny = 0;  // unit normal of the edge, pointing from pore a to pore b
  // cos of the angle between the normal and the centroid line c_b - c_a (in (0, 1]: the
  // centroids lie on either side of the edge).
  double cos_normal = 1;
};

// Convex-hull edge (i, j) of pore `pore`: a no-flow boundary.
struct HullEdge {
  int pore = -1;
  int i = -1, j = -1;
  int bond = -1;
  double length = 0;
  double nx = 0, ny = 0;  // outward unit normal
};

class FlowLattice {
 public:
  // Triangulates the particle centres (CGAL 2D Delaunay, exact predicates). Pores are
  // numbered by their sorted particle triple, throats and hull edges by (i, j), so the
  // numbering does not depend on CGAL's internal order.
  FlowLattice(const Packing& packing, const FlowParams& params = {});

  const FlowParams& params() const { return params_; }
  int particles() const { return particles_; }
  int pores() const { return static_cast<int>(pores_.size()); }
  int throats() const { return static_cast<int>(throats_.size()); }
  const std::vector<Pore>& pore_list() const { return pores_; }
  const std::vector<Throat>& throat_list() const { return throats_; }
  const std::vector<HullEdge>& hull() const { return hull_; }
  const Pore& pore(int k) const { return pores_[k]; }
  const Throat& throat(int t) const { return throats_[t]; }
  // Throat of bond b (-1 when the bond is a hull edge or not a Delaunay edge). Throats of
  // the pores (up to 3).
  int throat_of_bond(int b) const { return bond_throat_[b]; }
  const std::array<int, 3>& pore_throats(int k) const { return pore_throats_[k]; }
  // Pore whose triangle contains (x, y) (nearest centroid when outside the hull); O(pores).
  int locate(double x, double y) const;
  // Interior throats whose edge (i, j) crosses the segment (x0, y0)-(x1, y1), bonded or
  // not, sorted along the segment.
  std::vector<int> throats_crossing(double x0, double y0, double x1, double y1) const;

  // Properties. Changing them marks the conductance of the throat as changed; the solver
  // picks the changes up at its next step.
  void set_permeability(int t, double k);  // matrix permeability of throat t (m^2)
  double permeability(int t) const { return perm_[t]; }
  void set_porosity(int k, double phi);  // matrix porosity of pore k
  void set_viscosity(double mu);         // fluid viscosity (a stage's fluid); every throat
  double porosity(int k) const { return poro_[k]; }
  // Opens throat t as a fracture of mechanical aperture b (m, clipped at 0; the residual
  // aperture is added), or closes it (matrix flow only).
  void set_aperture(int t, double b);
  void close(int t);
  bool is_open(int t) const { return open_[t] != 0; }
  double aperture(int t) const { return aperture_[t]; }  // mechanical part (m)
  double hydraulic_aperture(int t) const;                // aperture + residual (0 when closed)
  // Least hydraulic aperture of open throat t for its conductance only (not its volume):
  // a throat beside a grain broken loose, which the fluid flows past (0: none).
  void set_free_aperture(int t, double b);
  double free_aperture(int t) const { return free_ap_[t]; }
  // Length of the fracture segment a throat represents, the L of b^3 h / (12 mu L) and of
  // its volume b L h. Default: the centroid distance. set_fracture_direction uses the
  // projection |(c_b - c_a) . t| on the crack's unit tangent t (floored at 1e-3 x the
  // distance), so a chain of throats along a straight crack adds up to the crack's length
  // instead of the longer zig-zag through the pore centroids.
  void set_fracture_length(int t, double L);
  void set_fracture_direction(int t, double tx, double ty);
  double fracture_length(int t) const { return frac_len_[t]; }

  // Derived quantities. Conductance (m^3 / (s Pa)) = matrix k (length x cos_normal) h /
  // (mu distance) + (open) b^3 h / (12 mu fracture_length). The face is the edge's
  // projection normal to the centroid line (cos_normal): a plain two-point flux between
  // centroids overstates flow through the flat triangles the hull makes along walls
  // (cos_normal ~ 0.01); measured k_eff / k = 1.52 and 1.39 in steady linear flow without
  // it, 1.008 and 1.007 with it (interior throats: median cos_normal 0.996).
  double conductance(int t) const;
  double matrix_volume(int k) const { return poro_[k] * pores_[k].area * params_.thickness; }
  // Open volume of the pore's fractures: each open throat contributes b L h, half to each
  // of its two pores.
  double fracture_volume(int k) const;
  double total_fracture_volume() const;
  // Compressive storage S_k = V_matrix c_t + V_frac c_f (m^3 / Pa).
  double storage(int k) const;
  // Incremented whenever a conductance changes (the solver compares it).
  std::uint64_t revision() const { return revision_; }

  // Fluid force on every particle (N; [2 i] = x, [2 i + 1] = y), seed 2.49 with the edge
  // as the surface: an interior edge carries (p_a - p_b) x length x h along the normal
  // from a to b, a hull edge p_a x length x h outward; each edge force is split equally
  // between its two particles.
  std::vector<double> fluid_forces(const std::vector<double>& pore_pressure) const;

 private:
  void touch(int t);
  FlowParams params_;
  int particles_ = 0;
  std::vector<double> px_, py_;  // particle centres
  std::vector<Pore> pores_;
  std::vector<Throat> throats_;
  std::vector<HullEdge> hull_;
  std::vector<int> bond_throat_;
  std::vector<std::array<int, 3>> pore_throats_;  // -1 where the edge is on the hull
  std::vector<double> perm_, poro_, aperture_, frac_len_, free_ap_;
  std::vector<char> open_;
  std::uint64_t revision_ = 1;
};

struct FlowSolverOptions {
  // Conductance and storage changes since the last factorisation are applied as rank-1
  // updates of the LDL' factor when there are at most this many (one per changed throat,
  // one per pore whose fracture volume changed); otherwise the matrix is refactored
  // numerically (same symbolic analysis). -1: adaptive, update while the columns are fewer
  // than max(16, unknowns / 200) (half the break-even measured in flow_lattice.cpp; a count,
  // not a timing, so results do not depend on the machine's load). 0: never update.
  int max_rank1_updates = -1;
  // Numeric refactorisation supernodal LL' (then converted to simplicial LDL' so it can be
  // updated) instead of simplicial LDL'; measured slower here, so off.
  bool supernodal_refactor = false;
  // Iterative refinement steps on the mass residual after each solve (stops early when
  // the residual is at round-off).
  int refinement_steps = 3;
  // Conductance and storage changes of at most this fraction of the value in the factor
  // are left out of it (the factor goes stale by at most that much per entry); the solve
  // then iterates on the exact mass residual, which contracts by at least this fraction per
  // solve (A_f (1 - s) <= A <= A_f (1 + s)), up to round-off, and refactors exactly when
  // it does not get there. 0: every change goes into the factor.
  double stale_tolerance = 0.0;
};

// Volumes of one step or cumulated (m^3). Balance: injected = stored + fracture - cavity +
// leaked.
struct MassBalance {
  double injected = 0;    // sum of source rates x dt
  double stored = 0;      // compressive storage: sum S_k (p^{n+1} - p^n) over free pores
  double fracture = 0;    // change of fracture volume of the free pores
  double leaked = 0;      // net outflow through fixed-pressure pores
  double cavity = 0;      // change of the unfilled (cavitated) volume of the free pores
  double throughput = 0;  // sum of |flow| through fixed-pressure pores (the scale of leaked)
  // Fluid in play at the end of the step: sum S_k |p_k| + fracture volume - cavity (m^3).
  double in_place = 0;
  double error() const { return injected - stored - fracture + cavity - leaked; }
  // |error| / max(|injected|, |stored|, |fracture|, throughput, 1e-6 in_place) (0 when
  // nothing moved). The in_place floor only matters in idle steps (shut-in, nothing pumped:
  // every term is round-off, e.g. stored = -1.9e-17 m^3 alone gave "relative error 1");
  // a 1e-8 tolerance then still means 1e-14 of the fluid in place.
  double relative_error() const;
};

struct StepStats {
  MassBalance balance;
  bool refactored = false;      // numeric factorisation this step
  int rank1_updates = 0;        // rank-1 updates applied this step
  int refinements = 0;          // iterative-refinement solves
  int stale_entries = 0;        // changes left out of the factor (FlowSolverOptions)
  bool stale_fallback = false;  // the stale factor did not converge: refactored
  int extra_refinement = 0;     // the exact factor's balance needed more refinement
  int update_fallbacks = 0;     // an updated factor gave non-finite pressures: refactored
  // FlowParams::cavitation: solves of the step (one per change of the set of cavitated
  // pores), whether that set settled, and how many pores end the step cavitated.
  int cavitation_solves = 0;
  bool cavitation_settled = true;
  int cavitated_pores = 0;
};

class FlowSolver {
 public:
  FlowSolver(const FlowLattice& lattice, const FlowSolverOptions& options = {});
  ~FlowSolver();
  FlowSolver(const FlowSolver&) = delete;
  FlowSolver& operator=(const FlowSolver&) = delete;

  // Fixed-pressure pores (Dirichlet). Changing the set redoes the symbolic analysis;
  // changing only the value does not.
  void fix_pressure(int pore, double p);
  void release_pressure(int pore);
  bool is_fixed(int pore) const { return fixed_[pore] != 0; }
  // Links pores into one pressure unknown (a wellbore and the perforation pores it feeds:
  // no pressure drop between them, DESIGN 3.5); returns the group's id. Each step solves
  // for one pressure of the group (pores linked at different pressures balance through
  // their own storage terms). A source on any of
  // them feeds the group; how it splits between the pores' fractures comes out of the
  // solve. Changing groups redoes the symbolic analysis. Fixed pores cannot be linked.
  int link_pores(const std::vector<int>& pores);
  void unlink_group(int group);
  std::vector<int> group_pores(int group) const;
  int group_of(int pore) const { return group_[pore]; }
  // Point source at a pore (m^3/s, positive = injection); replaces the previous rate.
  void set_injection(int pore, double rate);
  void clear_injections();
  // Pressure of every pore (fixed pores carry their fixed value) and, with cavitation, the
  // unfilled volume of every pore (m^3; empty: none). Setting them also takes the lattice's
  // current fracture volumes as the reference for the next step.
  void set_pressure(const std::vector<double>& p, const std::vector<double>& cavity = {});
  const std::vector<double>& pressure() const { return p_; }
  const std::vector<double>& cavity() const { return cavity_; }
  double total_cavity() const;

  // A fixed-stress term for the flow-mechanics coupling: until cleared, each step takes pore
  // k's fracture volume as its current one plus c[k] (p_k - p_ref[k]) (c in m^3/Pa: the
  // crack's compliance, measured from the mechanics), so a coupling iteration's flow answer
  // already sees how the crack opens under its own pressure change. Zero at p = p_ref: the
  // coupling's fixed point is unchanged. The step's balance counts the term as fracture
  // volume; a step solved after clear_stabilization() balances the physical volumes only.
  void set_stabilization(const std::vector<double>& c, const std::vector<double>& p_ref);
  void clear_stabilization();
  bool stabilized() const { return !stab_c_.empty(); }

  // One backward-Euler step of length dt (s). Fracture volume changes since the last step
  // (the lattice's apertures, set by the caller from the mechanics) act as given sinks.
  StepStats step(double dt);
  // Steady state (no storage); needs at least one fixed pore in every connected region.
  StepStats steady();

  const MassBalance& cumulative() const { return total_; }
  // Net flow (m^3/s) into the domain from fixed pore k in the last solve (negative: out).
  double fixed_inflow(int pore) const;
  // Flux a -> b through throat t at the current pressures (m^3/s).
  double throat_flux(int t) const;

 private:
  StepStats solve(double dt);
  void analyse();
  void factorize(double dt_inv);
  int update_factor(double dt_inv);
  void residual(double dt, const std::vector<double>& p, std::vector<double>& r) const;
  // Storage plus the fixed-stress term and, for a cavitated pore, its cavity's compliance
  // (m^3/Pa).
  double matrix_storage(int k) const;
  // The cavity's change this step at pressure pk (m^3): c (p_cav - pk) while cavitated (a
  // very compliant storage that holds the pressure at p_cav), else the refill of the cavity
  // the step began with.
  double cavity_change(int k, double pk) const;
  bool update_cavitation(const std::vector<double>& p, double dt);
  struct Chol;
  const FlowLattice* lat_;
  FlowSolverOptions opt_;
  std::vector<double> p_, q_, vfrac_ref_;
  std::vector<double> cavity_;             // unfilled volume of each pore at the step's start (m^3)
  std::vector<char> cavitated_;            // pores held at the cavitation pressure in this solve
  std::vector<double> cavity_c_;           // their compliance in the matrix (m^3/Pa)
  std::vector<double> stab_c_, stab_ref_;  // empty without the fixed-stress term
  bool stab_changed_ = false;
  std::vector<char> fixed_;
  std::vector<int> group_;  // per pore, -1 when not linked
  int groups_ = 0;
  int unknowns_ = 0;
  std::vector<int> free_index_, free_pores_;  // pore -> unknown (-1 fixed); all free pores
  std::unique_ptr<Chol> chol_;
  bool need_analysis_ = true;
  double factored_dt_inv_ = -1;
  std::uint64_t factored_revision_ = 0;
  std::vector<double> factored_g_;
  int stale_ = 0;  // entries of the factor that differ from the matrix
  MassBalance total_;
};

}  // namespace fracsim
