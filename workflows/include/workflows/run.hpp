#pragma once
// Running a workflow (docs/workflows.md): stages in dependency order, each skipped when its
// inputs, configuration and executables hash the same as at its last success.
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "workflows/workflow.hpp"

namespace workflows {

// What decides whether a stage is up to date: sha256 of its canonical resolved
// configuration (Stage::canonical), of each input (content_hash: files, or folders
// recursively; the config file of a project stage is one) and of each program it starts.
struct Fingerprint {
  std::string config_sha256;
  std::map<std::string, std::string> inputs;       // absolute path -> sha256
  std::map<std::string, std::string> executables;  // absolute path -> sha256
};
nlohmann::json to_json(const Fingerprint& f);

// Why a stage must run, or "" when it is up to date: `record` is its last success
// (OUT/.workflow/NAME.json, null when there is none), `outputs_sha256` the hash of its
// output folder now ("" when the folder is missing).
std::string stale_reason(const nlohmann::json& record, const Fingerprint& now,
                         const std::string& outputs_sha256);

// Applies `set` overrides (dotted key paths; a numeric part indexes a list, 0-based, e.g.
// "hypotheses.0.mask") to a YAML document; missing intermediate maps are created. Throws
// common::RunError naming the key when a path runs through a scalar or past a list's end.
void apply_overrides(YAML::Node& doc, const std::vector<std::pair<std::string, YAML::Node>>& set);

struct RunOptions {
  bool force = false;             // run every selected stage
  std::vector<std::string> only;  // run these and what they depend on (empty: all)
  int tail_lines = 20;            // lines of a failed stage's log to print
  ProgramLookup lookup;           // default_program_lookup() when empty
};

enum class Outcome { kRan, kSkipped, kFailed, kNotRun };
const char* outcome_name(Outcome o);

struct StageResult {
  std::string name;
  Outcome outcome = Outcome::kNotRun;
  std::string reason;  // why it ran, failed or was not run
  double seconds = 0;
  std::string log;  // OUT/logs/NAME.log
};

struct RunReport {
  std::vector<StageResult> stages;   // selected stages, in run order
  std::vector<std::string> figures;  // *.png in the outputs of the selected stages
  bool ok() const;
};

// Runs the workflow, progress on the default logger, failures (with the log's last lines)
// on `err`, the final summary (outputs, figures, logs) on `out`. Throws common::InputError
// for an unknown --only stage and common::RunError when OUT cannot be used (e.g. locked by
// another run).
RunReport run_workflow(const Workflow& wf, const RunOptions& options, std::ostream& out,
                       std::ostream& err);

}  // namespace workflows
