#pragma once
// External programs (OpenFOAM, OPM Flow, forward-run members, schedulers): always started
// with an argument vector, never through a shell string.
#include <sys/types.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace common {

using Env = std::vector<std::pair<std::string, std::string>>;

// Runs argv[0] (looked up on PATH when it has no '/') with the arguments argv[1..], as an
// argument vector (posix_spawn, no shell), stdin from /dev/null, stdout and stderr into
// `log_path` (truncated). `env` entries are set or replaced in the child's environment.
// Returns the exit status (128 + signal when killed). Throws common::RunError when the
// program cannot be started (e.g. "checkMesh: not found ... (install Debian's openfoam)").
int run_program(const std::vector<std::string>& argv, const std::string& log_path,
                const Env& env = {});

// How spawn_program starts a child.
struct SpawnOptions {
  std::string log_path;            // stdout + stderr; required
  bool append = false;             // append to the log instead of truncating it
  std::string workdir;             // the child's working folder (empty = the parent's)
  Env env;                         // set or replaced in the child's environment
  bool new_process_group = false;  // the child leads its own process group (pgid = pid),
                                   // so kill_group reaches its descendants too and a
                                   // terminal's Ctrl-C does not
};

// Starts argv as run_program does, without waiting. Returns the child's pid. Throws
// common::RunError when it cannot start (missing program, missing workdir, log not
// creatable); the message names the program and the log.
pid_t spawn_program(const std::vector<std::string>& argv, const SpawnOptions& options);

// Non-blocking wait: the exit status (128 + signal when killed) once the child has ended
// (the child is reaped), std::nullopt while it runs. Throws common::RunError when `pid`
// is not a child of this process.
std::optional<int> try_wait(pid_t pid);

// True once the child has ended, without reaping it: while the zombie remains its pid (and
// process-group id) cannot be reused, so kill_group on it is still safe.
bool has_exited(pid_t pid);

// Blocking wait; same status convention.
int wait_program(pid_t pid);

// Sends `sig` to the process group `pgid` (a child started with new_process_group).
// Returns false when the group no longer exists.
bool kill_group(pid_t pgid, int sig);

}  // namespace common
