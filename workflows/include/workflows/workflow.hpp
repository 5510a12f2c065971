#pragma once
// A workflow file (docs/workflows.md): stages with declared inputs and outputs, read,
// validated and resolved here; run by run.hpp. Every error in the file is a
// common::InputError "FILE:LINE: stages.NAME.key: what is wrong, what was expected".
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "common/config.hpp"
#include "common/error.hpp"

namespace workflows {

// The declared keys, for `workflow keys` and docs/workflows.md. The workflow file is read
// by this module (it has free-form maps such as `set` and `env` and lists of argument
// vectors that common::Config does not model), but every key it accepts is declared here.
const common::Schema& workflow_schema();

// Stage kinds: the project's executables, or any program as an argument vector.
bool is_project_kind(const std::string& kind);  // fracsim, mapper, assim

// A reference from one stage to another, where it was written (for cycle errors).
struct Reference {
  std::string stage;  // the stage referred to
  common::Location where;
  std::string key;  // e.g. "stages.map.inputs[0]"
};

struct Stage {
  std::string name, kind;
  common::Location where;  // the stage's key
  // Project kinds: the configuration file (absolute) and its overrides: dotted key path ->
  // YAML value, already substituted. With overrides the runner writes the edited file to
  // OUT/.workflow/config/NAME.yaml and passes that one.
  std::string config;
  std::vector<std::pair<std::string, YAML::Node>> set;
  std::vector<std::string> args;              // project kinds: extra command-line arguments
  std::vector<std::vector<std::string>> run;  // command: argument vectors, in order
  std::vector<std::pair<std::string, std::string>> env;
  std::vector<std::string> inputs;    // absolute paths (files or folders)
  std::vector<std::string> outputs;   // relative to the stage's folder; empty: the folder
  std::vector<std::string> after;     // explicit dependencies (stage names)
  std::vector<Reference> references;  // every ${stages.X.out} and `after` entry
  std::string out;                    // OUT/NAME, the stage's output folder once complete
  std::string work;                   // OUT/.workflow/tmp/NAME, where it runs (${out})
  // The resolved stage as canonical JSON text: its configuration for the skip test.
  std::string canonical;
  std::vector<std::string> depends;  // names of the stages it depends on (sorted, unique)
};

struct Workflow {
  std::string file;                // as given
  std::string dir;                 // absolute folder of the file: relative paths start here
  std::string out;                 // absolute output root
  std::vector<Stage> stages;       // in file order
  std::vector<std::size_t> order;  // indices into stages, dependencies first
  const Stage* find(const std::string& name) const;
};

// Finds a program by name: $FRACPIPE_BIN_DIR/NAME, else the build tree of the running
// workflow executable (<build>/{fracsim,mapper,assim,flow,workflows}/NAME), else PATH.
// Returns the absolute path, or std::nullopt.
using ProgramLookup = std::function<std::optional<std::string>(const std::string& name)>;
ProgramLookup default_program_lookup();

struct LoadOptions {
  std::string out;       // output root overriding the file's `out` (relative: to the cwd)
  ProgramLookup lookup;  // default_program_lookup() when empty
};

// Reads, validates, substitutes and sorts. Throws common::InputError (located) on any
// error of the file: YAML syntax, unknown or missing keys, bad kinds, unknown references,
// unclosed ${, dependency cycles, a missing configuration or input file (one that no stage
// produces).
Workflow load_workflow(const std::string& path, const LoadOptions& options = {});
Workflow load_workflow_string(const std::string& text, const std::string& file,
                              const LoadOptions& options = {});

// Substitution of ${...} in one string (exposed for the tests). `resolve` returns the
// value of a name or throws common::InputError itself; "$${" is a literal "${".
// Throws common::InputError at `where`/`key` on an unclosed "${" or an empty name.
std::string substitute(const std::string& text,
                       const std::function<std::string(const std::string& name)>& resolve,
                       const common::Location& where, const std::string& key);

// Topological order of `deps` (node -> the nodes it depends on), stable: among the nodes
// that are ready, the one first in `names` goes first. On a cycle returns std::nullopt
// and fills `cycle` with the nodes of one cycle in order (first == last).
std::optional<std::vector<std::string>> topological_order(
    const std::vector<std::string>& names,
    const std::map<std::string, std::vector<std::string>>& deps, std::vector<std::string>* cycle);

}  // namespace workflows
