#pragma once
// Where forward runs execute (DESIGN 6): a queue takes a batch of jobs (one per ensemble
// member), runs them, retries a failed one, and reports what happened to each. Jobs are
// argument vectors (never shell strings), each with its own working folder and log.
//
//   local  a pool of child processes, `width` at a time (default: the number of cores)
//   slurm  one sbatch job array per batch, state polled with scontrol/sacct
#include <memory>
#include <string>
#include <vector>

namespace assim {

struct Job {
  std::string name;               // unique in the batch, e.g. "member-017"
  std::vector<std::string> argv;  // argv[0] looked up on PATH when it has no '/'
  std::string workdir;            // created when missing; the job runs here
  std::string log;                // stdout + stderr (appended across attempts)
};

struct JobOutcome {
  std::string name;
  bool ok = false;     // exit status 0 on some attempt
  int exit_code = -1;  // of the last attempt (128 + signal when killed)
  int attempts = 0;
  double seconds = 0;  // wall time of the last attempt
  std::string log;
  std::string message;  // why it failed, when it did (names the log)
};

struct QueueOptions {
  std::string kind = "local";  // "local" | "slurm"
  int width = 0;               // local: concurrent processes; 0 = hardware cores
  int retries = 1;             // extra attempts for a failed job
  double timeout_s = 0;        // per attempt; 0 = none
  // slurm
  std::string partition;       // empty = the cluster default
  double poll_s = 0.5;         // scontrol/sacct polling period
  std::vector<std::string> sbatch_args;  // extra sbatch arguments
};

class Queue {
 public:
  virtual ~Queue() = default;
  // Runs every job (at most `width` at a time for local), blocks until all have ended;
  // outcomes in the order of `jobs`. Throws common::RunError only when the queue itself
  // cannot work (e.g. sbatch missing); a failing job is an outcome, not an exception.
  virtual std::vector<JobOutcome> run(const std::vector<Job>& jobs) = 0;
  virtual std::string kind() const = 0;
};

// Throws common::InputError for an unknown kind or invalid options.
std::unique_ptr<Queue> make_queue(const QueueOptions& options);

}  // namespace assim
