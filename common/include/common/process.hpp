#pragma once
// External programs (OpenFOAM, OPM Flow, forward-run members, schedulers): always started
// with an argument vector, never through a shell string.
#include <string>
#include <utility>
#include <vector>

namespace common {

// Runs argv[0] (looked up on PATH when it has no '/') with the arguments argv[1..], as an
// argument vector (posix_spawn, no shell), stdin from /dev/null, stdout and stderr into
// `log_path` (truncated). `env` entries are set or replaced in the child's environment.
// Returns the exit status (128 + signal when killed). Throws common::RunError when the
// program cannot be started (e.g. "checkMesh: not found ... (install Debian's openfoam)").
int run_program(const std::vector<std::string>& argv, const std::string& log_path,
                const std::vector<std::pair<std::string, std::string>>& env = {});

}  // namespace common
