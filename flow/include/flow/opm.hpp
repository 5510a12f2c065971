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

}  // namespace flow::opm
