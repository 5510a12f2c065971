#pragma once
// Assimilation with OPM Flow members (`forward: opm`, DESIGN 6): a black-oil Eclipse deck
// (SPE9 shipped in data/opm-data, PUNQ-S3 from the user's own copy), ES-MDA from time zero
// or a sequential EnKF whose members restart from their updated states.
//
// Parameters: m_l = ln of a permeability multiplier of layer group l, applied to PERMX,
// PERMY and PERMZ of its layers by MULTIPLY records appended to the deck's GRID section
// (flow::opm::write_edited_deck), so the deck's own heterogeneity within a layer is kept
// and only its level is uncertain. Prior m_l ~ N(ln_mean, ln_sd^2), independent.
// Data: summary vectors at report steps (`summary -r` keys, e.g. WBHP:PRODU2, WWIR:INJE1),
// in the deck's units, each with its measurement sd. A synthetic truth (a multiplier set
// drawn from the prior with truth.seed, or given) gives the observations: its data +
// N(0, sd^2).
// ES-MDA (Emerick & Reynolds 2013): every assimilation re-runs every member from time zero
// over the first schedule.report_steps report steps and updates m with all of their data,
// observation errors inflated by alpha_i (sum 1/alpha_i = 1).
// Sequential EnKF (update.method: enkf): the report steps are assimilated in cycles of
// update.cycle_steps; in each cycle every member runs only that cycle's report steps,
// starting (after the first cycle) from its own updated state, and the augmented vector
// [m; s; d] is updated with s = PRESSURE, SWAT, SGAS, RS of every cell at the end of the
// cycle (read from flow's UNRST). The next cycle's deck is the case's deck with the
// updated multipliers, the SOLUTION section replaced by those arrays and the schedule
// starting at the cycle's first report step (flow::opm::write_restart_deck).
//
// DIR/members/<j>/   MEMBER.DATA, out/ (flow's output), input.h5, output.h5, member.log
//                    (enkf: input.h5 /state/<ARRAY> holds the updated state the cycle
//                    starts from, output.h5 /state/<ARRAY> the state at its end)
// DIR/runs/          truth, re-runs of the prior and posterior means
// DIR/checkpoint/    case.yaml, meta.json (forward: opm), truth.h5, state.h5,
//                    iterations/<i>.h5 (one per ES-MDA iteration or EnKF cycle)
// DIR/assim.h5, DIR/summary.json
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "assim/enkf.hpp"
#include "assim/queue.hpp"
#include "common/config.hpp"
#include "flow/opm.hpp"

namespace assim {

const common::Schema& opm_schema();

struct OpmDatum {
  std::string key;  // summary key
  double sd = 0;    // measurement error sd, deck units
};

struct OpmCase {
  std::string file, dir, text;
  long seed = 0;
  std::string deck;  // absolute or relative to the working folder, checked to exist
  std::string flow_exe = "flow";
  std::vector<std::string> flow_args;
  std::vector<std::vector<int>> groups;  // 1-based layers of each parameter
  std::vector<std::string> keywords;     // PERMX, PERMY, PERMZ
  int nx = 0, ny = 0, nz = 0;
  double ln_mean = 0, ln_sd = 0.5;
  bool truth_enabled = true;
  long truth_seed = 0;
  std::vector<double> truth_ln;  // empty: drawn
  std::vector<OpmDatum> data;
  int report_steps = 0, forecast_steps = 0;
  int members = 0;
  double min_member_fraction = 0.8;
  std::vector<double> alphas;
  std::string method = "esmda";  // "esmda" | "enkf" (sequential, restarts)
  int cycle_steps = 1;           // enkf: report steps per cycle (divides report_steps)
  AnalysisOptions analysis;
  QueueOptions queue;
  bool inline_runs = false;

  int parameters() const { return static_cast<int>(groups.size()); }
  int keys() const { return static_cast<int>(data.size()); }
  bool sequential() const { return method == "enkf"; }
  // Analyses: ES-MDA iterations or EnKF cycles.
  int analyses() const {
    return sequential() ? report_steps / cycle_steps : static_cast<int>(alphas.size());
  }
};

// True when the YAML text has a top-level `forward: opm` line.
bool is_opm_case_text(const std::string& text);
bool is_opm_case_file(const std::string& path);

// Parses and validates (common::InputError, located; a missing deck names the key `deck`,
// the path tried and what was expected there).
OpmCase load_opm_case_text(const std::string& text, const std::string& name,
                           const std::string& dir);
OpmCase load_opm_case(const std::string& path);

// The member's deck: DECK with the layer multipliers exp(m) and the schedule cut after
// `steps` report steps.
void write_member_deck(const OpmCase& c, const Eigen::VectorXd& m, int steps,
                       const std::string& out_deck);
// Runs one member in DIR (deck, flow, summary): data (steps x keys). common::RunError
// naming flow's log on failure.
Eigen::MatrixXd opm_forward(const OpmCase& c, const Eigen::VectorXd& m, int steps,
                            const std::string& dir);

// Sequential EnKF members. The deck of report steps start+1 .. start+steps: the case's deck
// with the multipliers exp(m), the schedule cut after start + steps report steps and
// unified restart output at every report step (UNIFOUT, RPTRST 'BASIC=2', replacing the
// deck's own RPTRST in SCHEDULE); when start > 0 it starts from `state` (the state at the
// end of report step `start`; its report_step and time are set here) through
// flow::opm::write_restart_deck: SOLUTION = PRESSURE, SWAT, SGAS, RS arrays, schedule from
// report step start + 1, START moved there.
void write_member_deck(const OpmCase& c, const Eigen::VectorXd& m, int start, int steps,
                       const flow::opm::CellState* state, const std::string& out_deck);
struct OpmRun {
  Eigen::MatrixXd data;        // steps x keys
  flow::opm::CellState state;  // at the end of the run (its report_step: start + steps)
  double seconds = 0;          // flow's wall time
};
// Writes that deck in DIR, runs flow and reads the data and the final state.
OpmRun opm_forward_from(const OpmCase& c, const Eigen::VectorXd& m, int start, int steps,
                        const flow::opm::CellState* state, const std::string& dir);
// `assim member DIR` for an OPM member (input.h5 with /ln_multipliers).
int opm_member_main(const std::string& dir);

nlohmann::json run_opm_case(const std::string& case_path, const std::string& out_dir,
                            const std::string& member_exe);
nlohmann::json resume_opm_case(const std::string& out_dir, const std::string& member_exe);

}  // namespace assim
