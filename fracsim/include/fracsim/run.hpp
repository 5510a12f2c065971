#pragma once
// `fracsim run`: the whole simulation of a scene, step by named step (genesis ->
// calibration -> in-situ stress -> cracks -> load steps of equilibrate-and-break), each
// timed, then the output folder (result.h5, result.xdmf, summary.json).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/log.hpp"
#include "fracsim/calibration.hpp"
#include "fracsim/scene.hpp"

namespace fracsim {

struct RunOptions {
  bool quiet = false;
  std::string cache_dir;  // "" -> common::cache_dir(); "-" disables the packing cache
};

struct Snapshot {
  double time = 0;
  std::vector<double> ux, uy, theta;
  std::vector<std::int32_t> bond_state;
  std::vector<double> pore_pressure;  // coupled runs: the flow lattice's pores (Pa)
};

struct CrackResult {
  Crack crack;
  std::vector<CrackCut> cuts;
  std::vector<double> opening;  // per cut at the end
};

struct WellboreSeries {
  std::string name;
  double x = 0, y = 0;
  std::vector<double> time, pressure, rate;  // s, Pa (pore pressure at the source), m^3/s
  // Per step: how many of its coupling rounds ended above flow.coupling.tolerance (at their
  // best iterate). Such a step's pressure answers displacements the fluid did not balance,
  // and can spike (measured: 368 MPa for one step amid 60 MPa, 41 213 discs).
  std::vector<std::int32_t> unconverged_rounds;
  double injected = 0;  // m^3
  // Wells with clusters: what each cluster took (m^3/s per step; the split of the pump
  // rate, from the solve) and its name.
  std::vector<std::string> cluster_names;
  std::vector<std::vector<double>> cluster_rate;      // [cluster][step]
  std::vector<std::vector<double>> cluster_pressure;  // [cluster][step], Pa at its perforation
};

// The formation's breakdown in a wellbore pressure series: the first peak from which the
// pressure then falls by at least `drop` of it (the rock gave way and the fracture took the
// fluid), or the largest pressure when it never falls so. A later peak, e.g. a pocket of
// crushed rock pumped up after the fracture ran, is not the breakdown.
struct Breakdown {
  double pressure = 0, time = 0;
  std::size_t index = 0;  // the sample
  bool fell = false;      // whether the pressure fell from it by `drop` (else: the peak)
};
Breakdown find_breakdown(const std::vector<double>& time, const std::vector<double>& pressure,
                         double drop = 0.05);

// Where fractures start: an injection point or a perforation cluster (summary per source).
struct FractureSource {
  std::string name;
  double x = 0, y = 0;
};

struct RunResult {
  Packing packing;
  Calibration calibration;
  std::vector<BondState> bond_state;
  std::vector<double> break_time;
  std::vector<std::int8_t> break_mode;
  Eigen::VectorXd u;
  std::vector<double> mean_stress;  // per particle at the end (Pa, tension positive)
  std::vector<Event> events;
  std::vector<Snapshot> snapshots;
  std::vector<CrackResult> cracks;
  std::array<double, 2> in_situ_stress{0, 0};  // achieved mean wall stress (x, y), compressive
  std::vector<std::string> effects;
  nlohmann::json summary;
  // Flow (only when the scene injects).
  std::vector<WellboreSeries> wellbores;
  std::vector<FractureSource> sources;
  std::vector<double> pore_x, pore_y, pore_pressure;
  std::vector<double> pore_cavity;  // fluid.cavitation: unfilled volume per pore at the end (m^3)
  // Particle pairs without a bond whose void is open and holds fluid at the end.
  std::vector<std::array<int, 2>> wet_voids;
  double max_mass_balance_error = 0;  // largest per-step relative error
  double cumulative_mass_balance_error = 0;
  long flow_steps = 0, time_step_cuts = 0, coupling_passes = 0;
  long coupling_unconverged = 0;  // rounds left above flow.coupling.tolerance (cap or stall)
  long unstable_bursts = 0;  // steps kept although too many bonds broke (time.max_breaks_per_step)
  long loose_particles = 0;  // broken loose (no intact path to a held piece) at the end
  // Bonds past the failure criterion under the in-situ stress alone, and those broken at
  // t = 0 as the rock settled under it (before pumping).
  long in_situ_overstressed_bonds = 0, in_situ_breaks = 0;
  long intact_margin_bonds = 0;     // bonds held unbreakable by domain.intact_margin
  long relaxation_fallbacks = 0;    // mechanics solves the relaxation solver had to finish
  long mechanics_solves = 0;        // equilibrium solves in the coupled run
  long mechanics_passes = 0;        // their factor solves (active-set passes and refinements)
  long flow_factorizations = 0;     // numeric factorisations of the flow matrix
  long flow_rank1_columns = 0;      // rank-1 factor updates applied instead
  long flow_refinements = 0;        // iterative-refinement solves of the flow
  long flow_stale_fallbacks = 0;    // solves the stale factor could not finish (refactored)
  long flow_extra_refinements = 0;  // exact-factor solves refined on for their balance
  long flow_update_fallbacks = 0;   // updated factors that gave non-finite pressures
  long coupling_fallbacks = 0;      // coupling passes where IQN-ILS fell back to relaxation
  long coupling_restarts = 0;       // IQN-ILS histories dropped (flow.coupling.restart_stagnant)
  // fluid.cavitation: the most pores cavitated at the end of a step, the flow solves the
  // cavitated sets took, and solves whose set had not settled after the cap.
  int cavitated_pores_max = 0;
  long cavitation_solves = 0, cavitation_unsettled = 0;
  double end_time = 0;
  std::string stop_reason;  // why the run ended before the scene's end time ("" if it did not)
  double final_residual = 0;
};

// Runs the scene in memory (tests use this directly).
RunResult simulate(const Scene& scene, const RunOptions& opt = {});

// A request to stop (`fracsim run` makes one on SIGINT and SIGTERM, e.g. a Slurm time limit):
// the coupled loop checks it before each time step and each coupling iteration, rolls back
// the unfinished step, and ends the run with stop_reason "interrupted by signal N ...", so
// the outputs hold the steps accepted before. Async-signal-safe (a lock-free atomic).
void request_stop(int signal) noexcept;
int stop_requested() noexcept;  // the signal asked for, 0 if none
// simulate() and write DIR/result.h5, DIR/result.xdmf, DIR/summary.json atomically.
RunResult run_to_folder(const Scene& scene, const std::string& out_dir, const RunOptions& opt = {});

class FlowLattice;

namespace detail {
Snapshot take_snapshot(const Model& m, const Eigen::VectorXd& u, double t);
// The coupled loop (DESIGN 3.4, seed 2.4.5): flow step, fluid forces, equilibrate and
// break, apertures updated; adaptive time steps.
void run_coupled(const Scene& scene, Model& m, MechanicsSolver& solver, Eigen::VectorXd& u,
                 RunResult& r, common::PhaseTimer& timer);
// Apertures of the flow lattice from the displacements u: each broken bond's throat (and
// each bondless pair a crack joined to fluid crosses: one reaching a natural fracture, a cut
// notch or one of wet_pores) opens with the pair's relative displacement normal to the local
// crack; throat_bond[t] is the bond of throat t (-1: none). Returns per throat whether it is
// part of a crack joined to fluid (a broken throat or an open void of such a crack).
// keep_open (one flag per throat, or null): voids flagged stay open (wet) even where their
// pair has closed again, and every void open and wet on return is flagged.
// loose (one flag per particle, or null) with loose_aperture > 0: the throats of a particle
// broken loose are part of the crack whatever their pair does, and conduct at least as a
// fracture of aperture loose_aperture (FlowLattice::set_free_aperture): the fluid flows past
// the grains it carries.
std::vector<char> update_apertures(const Model& m, const Eigen::VectorXd& u, FlowLattice& lat,
                                   const std::vector<int>& throat_bond,
                                   const std::vector<int>& wet_pores = {},
                                   std::vector<char>* keep_open = nullptr,
                                   const std::vector<char>* loose = nullptr,
                                   double loose_aperture = 0);
// summary.json's "fractures": per source (point source or perforation cluster) the cracked
// bonds nearest to it along the crack network (cracked bonds and r.wet_voids), their
// length along the principal axis, reach, tip, largest aperture and deviation from S_Hmax.
nlohmann::json fracture_summary(const Scene& scene, const RunResult& r, const Model& m,
                                const Eigen::VectorXd& u);
}  // namespace detail

void write_outputs(const Scene& scene, const RunResult& r, const std::string& h5_path,
                   const std::string& xdmf_path, const std::string& h5_name_in_xdmf);

}  // namespace fracsim
