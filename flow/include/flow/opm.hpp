#pragma once
// OPM Flow forward model (DESIGN 5, third bullet): runs Debian's `flow` (black oil) on an
// Eclipse deck and reads its summary vectors through opm-common's Opm::EclIO::ESmry.
// Summary values are in the deck's own units (METRIC: bar, sm3/day, days; FIELD: psia,
// stb/day, days), as `summary` prints them; unit() says which.
#include <memory>
#include <string>
#include <vector>

namespace flow::opm {

struct FlowRun {
  std::string summary;  // OUTPUT_DIR/CASE, for Summary
  std::string log;      // captured output of flow
  double seconds = 0;   // wall clock
};

// Runs `flow DECK --output-dir=OUTPUT_DIR [extra_args...]` as an argument vector with its
// output captured in OUTPUT_DIR/CASE.flow.log (CASE = the deck's name without .DATA).
// OUTPUT_DIR is created. Throws common::RunError naming the log when flow cannot be started
// (not installed: Debian's libopm-simulators-bin), exits non-zero (a bad deck exits 1) or
// leaves no CASE.SMSPEC; common::InputError when the deck does not exist.
FlowRun run_flow(const std::string& deck, const std::string& output_dir,
                 const std::vector<std::string>& extra_args = {},
                 const std::string& executable = "flow");

// Summary vectors of a finished run: PATH is OUTPUT_DIR/CASE (or CASE.SMSPEC). Keys as
// `summary` spells them: "WBHP:PROD", "WOPR:PROD", "WGOR:PROD", "FOPT", "TIME".
class Summary {
 public:
  explicit Summary(const std::string& path);  // common::RunError when unreadable
  ~Summary();
  Summary(Summary&&) noexcept;
  Summary& operator=(Summary&&) noexcept;

  bool has(const std::string& key) const;
  std::vector<std::string> keys() const;
  // Every time step flow wrote (what `summary CASE KEY` prints). common::RunError naming
  // the file and the key when absent.
  std::vector<double> get(const std::string& key) const;
  // At the report steps only (what `summary -r CASE KEY` prints).
  std::vector<double> get_report(const std::string& key) const;
  std::string unit(const std::string& key) const;
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// ---------------------------------------------------------------------------------------
// Restarting from an edited state (sequential EnKF, issue 5 deliverable 4): the state of
// a run at a report step, read from its unified restart file, and a new deck that starts
// from a given state instead of its equilibration.

// Per-cell state, global cell order (i fastest, then j, then k), in the deck's units
// (FIELD: psia, Mscf/stb; METRIC: bar, sm3/sm3). Inactive cells hold 0.
struct CellState {
  std::vector<double> pressure;
  std::vector<double> swat;  // empty when the deck has no water phase
  std::vector<double> sgas;  // empty when the deck has no gas phase
  std::vector<double> rs;    // empty unless the deck has dissolved gas (DISGAS)
  int report_step = 0;       // the state is at the end of this report step
  double time_days = 0;      // simulated days since START
};

// Reads report step `report_step` of CASE.UNRST (CASE = OUTPUT_DIR/NAME as FlowRun::summary;
// the deck must ask for unified restart output: UNIFOUT in RUNSPEC and RPTRST 'BASIC=n'
// in SCHEDULE) with CASE.EGRID for the active cells. Throws common::RunError naming the
// file when it, the step or PRESSURE is missing.
CellState read_restart_state(const std::string& case_path, int report_step);

// Writes OUT_DECK: a copy of DECK that starts from `state` at its report step:
//  - SOLUTION: the equilibration keywords (EQUIL, RSVD, RVVD, PBVD, PDVD) are replaced by
//    PRESSURE, SWAT, SGAS and RS (each present when the deck has that phase / DISGAS);
//  - SCHEDULE: the first state.report_step report steps (TSTEP entries, DATES records)
//    are dropped; the keywords between them (well specifications and controls) stay, as
//    they still apply; START moves forward to the restart date (whole days only);
//  - INCLUDE paths become absolute, so OUT_DECK may live in another folder.
// The new run's TIME counts from the restart. What a restart file would carry besides
// the cell state is not carried: well states start afresh and the time step restarts
// from flow's initial step. Decks with VAPOIL (RV), ACTIONX or UDQ are refused. Throws
// common::InputError (located in DECK) when DECK cannot be edited so, or when the state's
// sizes do not match DIMENS; common::RunError when a file cannot be read or written.
void write_restart_deck(const std::string& deck, const std::string& out_deck,
                        const CellState& state);

// ---------------------------------------------------------------------------------------
// Edited copies of a deck for ensemble runs from time zero (ES-MDA, assim/opm_case.hpp).

// NX, NY, NZ of DIMENS. common::InputError (located in DECK) when it is missing or bad,
// or when DECK does not exist.
std::vector<int> deck_dimensions(const std::string& deck);

struct DeckEdit {
  // Inserted at the end of the GRID section (after everything the deck itself does
  // there, INCLUDE files too), e.g. MULTIPLY records on PERMX. Empty: nothing.
  std::string grid_append;
  // > 0: the SCHEDULE ends (END) after this many report steps (TSTEP entries, DATES
  // records); 0: the whole schedule.
  int report_steps = 0;
};

// Writes OUT_DECK: a copy of DECK with the edits and INCLUDE paths made absolute (so
// OUT_DECK may live in another folder). Throws common::InputError (located in DECK) when
// the deck has no GRID section, or fewer report steps than asked; common::RunError when
// a file cannot be read or written.
void write_edited_deck(const std::string& deck, const std::string& out_deck, const DeckEdit& edit);

}  // namespace flow::opm
