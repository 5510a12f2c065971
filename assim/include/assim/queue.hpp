#pragma once
// Where forward runs execute (DESIGN 6): a queue takes a batch of jobs (one per ensemble
// member), runs them, retries a failed one, and reports what happened to each. Jobs are
// argument vectors (never shell strings), each with its own working folder and log.
//
//   local  a pool of child processes, `width` at a time (default: the number of cores)
//   slurm  one sbatch job array per batch, state polled with scontrol (exit codes come
//          from files the task runner writes, so no slurmdbd/sacct is needed)
//
// Both kinds: the workdir is created when missing and the job runs there (relative paths
// in argv resolve against it); a relative `log` or `workdir` is taken against the
// caller's working folder. Each attempt appends a header line and an end line, both
// starting with "[fracpipe queue]", to the log around the program's own output. A job's
// processes end with it: when the program exits, timed out or not, whatever it left
// running in its process group is killed. SIGINT/SIGTERM received while run() waits stop
// every running job (SIGTERM to its process group, SIGKILL after kill_grace_s; slurm:
// scancel of the batch's arrays) before the signal takes its previous effect (the
// default: the process ends with it; a handler of the caller's: run() throws RunError).
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace assim {

struct Job {
  std::string name;               // unique in the batch, e.g. "member-017"
  std::vector<std::string> argv;  // argv[0] looked up on PATH when it has no '/'
  std::string workdir;            // created when missing; the job runs here
  std::string log;                // stdout + stderr (appended across attempts);
                                  // empty = "<workdir>/<name>.log"
  // Added: set or replaced in the job's environment (e.g. OMP_NUM_THREADS=1).
  std::vector<std::pair<std::string, std::string>> env;
};

struct JobOutcome {
  std::string name;
  bool ok = false;     // exit status 0 on some attempt
  int exit_code = -1;  // of the last attempt (128 + signal when killed; -1 never started)
  int attempts = 0;
  double seconds = 0;  // wall time of the last attempt
  std::string log;
  std::string message;     // why it failed, when it did (names the log)
  bool timed_out = false;  // added: the last attempt was stopped at timeout_s
  // Added (local queue): when the last attempt started, in seconds after run() began; -1
  // when it never did.
  double started_s = -1;
};

struct QueueOptions {
  std::string kind = "local";  // "local" | "slurm"
  int width = 0;               // local: concurrent processes; 0 = hardware cores
                               // slurm (added): > 0 = at most this many array tasks at
                               // once (sbatch --array=...%width); 0 = no limit
  int retries = 1;             // extra attempts for a failed job (a program that cannot
                               // be started at all is not retried)
  double timeout_s = 0;        // per attempt; 0 = none
  // slurm
  std::string partition;                 // empty = the cluster default
  double poll_s = 0.5;                   // scontrol polling period
  std::vector<std::string> sbatch_args;  // extra sbatch arguments
  // Added:
  double kill_grace_s = 2;  // SIGTERM -> SIGKILL delay when stopping a job
  // slurm: folder for the batch script, the job list and the exit-code files; it must
  // be visible from the compute nodes. Empty = "<parent of the first job's workdir>/
  // .slurm-queue". Each run() uses a fresh "batch-<pid>-<n>" folder inside.
  std::string spool_dir;
};

class Queue {
 public:
  virtual ~Queue() = default;
  // Runs every job (at most `width` at a time for local), blocks until all have ended;
  // outcomes in the order of `jobs`. Throws common::RunError only when the queue itself
  // cannot work (e.g. sbatch missing); a failing job is an outcome, not an exception.
  // Throws common::InputError (key "jobs[i].field") for a malformed job list: empty
  // name, argv or workdir, a duplicate name.
  virtual std::vector<JobOutcome> run(const std::vector<Job>& jobs) = 0;
  virtual std::string kind() const = 0;
};

// Throws common::InputError for an unknown kind or invalid options.
std::unique_ptr<Queue> make_queue(const QueueOptions& options);

// Added: the cores this process may run on (sched_getaffinity), at least 1; the default
// local width.
int hardware_cores();

}  // namespace assim
