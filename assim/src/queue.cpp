#include "assim/queue.hpp"

#include <sched.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "common/error.hpp"
#include "common/process.hpp"

namespace fs = std::filesystem;

namespace assim {
namespace detail {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void sleep_s(double s) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(s);
  ts.tv_nsec = static_cast<long>((s - static_cast<double>(ts.tv_sec)) * 1e9);
  nanosleep(&ts, nullptr);  // a signal cuts it short, which is what the loops want
}

std::string fmt_seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g s", s);
  return buf;
}

// Human-readable argv for log lines only (never executed).
std::string quoted(const std::vector<std::string>& argv) {
  std::string out;
  for (const auto& a : argv) {
    if (!out.empty()) out += ' ';
    const bool plain = !a.empty() && a.find_first_of(" \t\n'\"\\$`") == std::string::npos;
    out += plain ? a : "'" + a + "'";
  }
  return out;
}

void append_line(const std::string& path, const std::string& line) {
  std::ofstream f(path, std::ios::app);
  f << line << '\n';
}

// SIGINT/SIGTERM while a queue waits: the handler only records the signal; the waiting
// loop notices, stops the jobs and then calls finish(). Nested or concurrent runs share
// one installation (counted).
std::atomic<int> g_signal{0};
std::mutex g_signal_mutex;
int g_signal_users = 0;
struct sigaction g_previous[2];
bool g_installed[2] = {false, false};
constexpr int kSignals[2] = {SIGINT, SIGTERM};

extern "C" void queue_signal_handler(int sig) {
  g_signal.store(sig);
}

class SignalGuard {
 public:
  SignalGuard() {
    std::lock_guard<std::mutex> lock(g_signal_mutex);
    if (g_signal_users++ > 0) return;
    g_signal.store(0);
    for (int i = 0; i < 2; ++i) {
      struct sigaction current {};
      sigaction(kSignals[i], nullptr, &current);
      g_installed[i] = current.sa_handler != SIG_IGN;  // an ignored signal stays ignored
      if (!g_installed[i]) continue;
      struct sigaction sa {};
      sa.sa_handler = queue_signal_handler;
      sigemptyset(&sa.sa_mask);
      sa.sa_flags = 0;  // no SA_RESTART: the waiting loop's sleep returns early
      sigaction(kSignals[i], &sa, &g_previous[i]);
    }
  }
  ~SignalGuard() {
    std::lock_guard<std::mutex> lock(g_signal_mutex);
    if (dismissed_ || --g_signal_users > 0) return;
    for (int i = 0; i < 2; ++i)
      if (g_installed[i]) sigaction(kSignals[i], &g_previous[i], nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

  static int pending() { return g_signal.load(); }

  // After the jobs are stopped: restore the previous dispositions and let the signal
  // take its previous effect; when the process is still alive afterwards (the caller
  // had a handler of its own), throw.
  [[noreturn]] void finish(int sig, const std::string& what) {
    {
      std::lock_guard<std::mutex> lock(g_signal_mutex);
      for (int i = 0; i < 2; ++i)
        if (g_installed[i]) sigaction(kSignals[i], &g_previous[i], nullptr);
      for (int i = 0; i < 2; ++i) g_installed[i] = false;
      g_signal_users = 0;
      dismissed_ = true;
    }
    ::raise(sig);
    throw common::RunError("queue interrupted by signal " + std::to_string(sig) + ": " + what);
  }

 private:
  bool dismissed_ = false;
};

void validate_jobs(const std::vector<Job>& jobs) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const std::string key = "jobs[" + std::to_string(i) + "]";
    if (jobs[i].name.empty()) throw common::InputError({}, key + ".name", "empty job name");
    if (!names.insert(jobs[i].name).second)
      throw common::InputError({}, key + ".name", "duplicate job name '" + jobs[i].name + "'");
    if (jobs[i].argv.empty() || jobs[i].argv[0].empty())
      throw common::InputError({}, key + ".argv", "job '" + jobs[i].name + "' has no program");
    if (jobs[i].workdir.empty())
      throw common::InputError({}, key + ".workdir", "job '" + jobs[i].name + "' has no workdir");
  }
}

std::string log_of(const Job& job) {
  return job.log.empty() ? (fs::path(job.workdir) / (job.name + ".log")).string() : job.log;
}

// ---------------------------------------------------------------------------------------
// local: a pool of child processes, each in its own process group.

class LocalQueue : public Queue {
 public:
  explicit LocalQueue(const QueueOptions& options) : options_(options) {
    if (options_.width == 0) options_.width = hardware_cores();
  }
  std::string kind() const override { return "local"; }
  std::vector<JobOutcome> run(const std::vector<Job>& jobs) override;

 private:
  struct Running {
    std::size_t job = 0;
    pid_t pid = 0;
    Clock::time_point start;
    bool timed_out = false;
    bool term_sent = false;
    Clock::time_point term_time;
  };
  // Starts the next attempt of job i; false when it could not start (outcome final).
  bool start(const Job& job, JobOutcome& out, std::vector<Running>& running, std::size_t i);
  void stop_all(std::vector<Running>& running, const std::vector<Job>& jobs,
                std::vector<JobOutcome>& out, const std::string& why);

  QueueOptions options_;
  Clock::time_point run_start_;  // of the current run()
};

bool LocalQueue::start(const Job& job, JobOutcome& out, std::vector<Running>& running,
                       std::size_t i) {
  ++out.attempts;
  const int total = options_.retries + 1;
  std::error_code ec;
  const fs::path log_parent = fs::path(out.log).parent_path();
  if (!log_parent.empty()) fs::create_directories(log_parent, ec);
  fs::create_directories(job.workdir, ec);
  if (ec) {
    out.exit_code = -1;
    out.message = "job " + job.name + ": cannot create workdir " + job.workdir + ": " +
                  ec.message() + " (log: " + out.log + ")";
    append_line(out.log, "[fracpipe queue] " + out.message);
    return false;
  }
  append_line(out.log, "[fracpipe queue] " + job.name + " attempt " + std::to_string(out.attempts) +
                           " of " + std::to_string(total) + " in " + job.workdir + ": " +
                           quoted(job.argv));
  common::SpawnOptions so;
  so.log_path = out.log;
  so.append = true;
  so.workdir = job.workdir;
  so.env = job.env;
  so.new_process_group = true;
  Running r;
  r.job = i;
  r.start = Clock::now();
  out.started_s = std::chrono::duration<double>(r.start - run_start_).count();
  try {
    r.pid = common::spawn_program(job.argv, so);
  } catch (const common::RunError& e) {
    out.exit_code = -1;
    out.seconds = seconds_since(r.start);
    out.message = "job " + job.name + ": " + e.what();
    append_line(out.log, "[fracpipe queue] " + out.message);
    return false;
  }
  running.push_back(r);
  return true;
}

void LocalQueue::stop_all(std::vector<Running>& running, const std::vector<Job>& jobs,
                          std::vector<JobOutcome>& out, const std::string& why) {
  for (auto& r : running) common::kill_group(r.pid, SIGTERM);
  const auto t0 = Clock::now();
  bool killed = false;
  while (!running.empty()) {
    for (auto it = running.begin(); it != running.end();) {
      if (common::has_exited(it->pid)) {
        common::kill_group(it->pid, SIGKILL);
        const int code = common::wait_program(it->pid);
        JobOutcome& o = out[it->job];
        o.exit_code = code;
        o.seconds = seconds_since(it->start);
        o.message = "job " + jobs[it->job].name + ": stopped by " + why + " (log: " + o.log + ")";
        append_line(o.log, "[fracpipe queue] " + o.message);
        it = running.erase(it);
      } else {
        ++it;
      }
    }
    if (!killed && seconds_since(t0) > options_.kill_grace_s) {
      for (auto& r : running) common::kill_group(r.pid, SIGKILL);
      killed = true;
    }
    if (!running.empty()) sleep_s(0.01);
  }
}

std::vector<JobOutcome> LocalQueue::run(const std::vector<Job>& jobs) {
  validate_jobs(jobs);
  run_start_ = Clock::now();
  std::vector<JobOutcome> out(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    out[i].name = jobs[i].name;
    out[i].log = log_of(jobs[i]);
  }
  std::deque<std::size_t> pending;
  for (std::size_t i = 0; i < jobs.size(); ++i) pending.push_back(i);
  std::vector<Running> running;
  SignalGuard guard;
  const auto width = static_cast<std::size_t>(options_.width);
  while (!pending.empty() || !running.empty()) {
    if (const int sig = SignalGuard::pending()) {
      const std::size_t n = running.size();
      stop_all(running, jobs, out, "signal " + std::to_string(sig) + " to the queue");
      guard.finish(sig, std::to_string(n) + " running job(s) stopped");
    }
    try {
      while (running.size() < width && !pending.empty()) {
        const std::size_t i = pending.front();
        pending.pop_front();
        start(jobs[i], out[i], running, i);
      }
      bool progressed = false;
      for (auto it = running.begin(); it != running.end();) {
        JobOutcome& o = out[it->job];
        const Job& job = jobs[it->job];
        if (common::has_exited(it->pid)) {
          common::kill_group(it->pid, SIGKILL);  // what the job left behind ends with it
          const int code = common::wait_program(it->pid);
          o.exit_code = code;
          o.seconds = seconds_since(it->start);
          o.timed_out = it->timed_out;
          o.ok = code == 0 && !it->timed_out;
          std::string end = it->timed_out ? "timed out after " + fmt_seconds(options_.timeout_s)
                                          : "exit code " + std::to_string(code);
          append_line(o.log, "[fracpipe queue] " + job.name + " attempt " +
                                 std::to_string(o.attempts) + " ended: " + end + " after " +
                                 fmt_seconds(o.seconds));
          if (o.ok) {
            o.message.clear();
          } else if (o.attempts <= options_.retries) {
            pending.push_back(it->job);
          } else {
            o.message = "job " + job.name + " failed after " + std::to_string(o.attempts) +
                        " attempt(s); last: " + end + " (log: " + o.log + ")";
          }
          it = running.erase(it);
          progressed = true;
          continue;
        }
        if (options_.timeout_s > 0) {
          if (!it->timed_out && seconds_since(it->start) > options_.timeout_s) {
            it->timed_out = true;
            it->term_sent = true;
            it->term_time = Clock::now();
            common::kill_group(it->pid, SIGTERM);
          } else if (it->term_sent && seconds_since(it->term_time) > options_.kill_grace_s) {
            common::kill_group(it->pid, SIGKILL);
            it->term_sent = false;
          }
        }
        ++it;
      }
      if (!progressed) sleep_s(0.005);
    } catch (const std::exception& e) {
      // the queue itself broke (e.g. waitpid failed): no job may outlive it
      stop_all(running, jobs, out, std::string("a queue error: ") + e.what());
      throw;
    }
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// slurm: one sbatch job array per attempt round. Task i of the array runs job i: a
// generated bash runner reads the job's workdir, log, environment and argv from the
// NUL-separated file "task-<i>" in the batch folder (never evaluating any of it), runs the
// program there and writes "exit-<i>.<attempt>" (exit code, start, end). The parent polls
// `scontrol show job -o` and those files; a task that ran past timeout_s is scancel'led.

constexpr double kControllerPatienceS = 120;  // scontrol failing this long ends the run

constexpr const char* kRunner = R"RUNNER(#!/bin/bash
# fracpipe slurm queue runner (generated by assim/src/queue.cpp). Array task N runs the
# job stored NUL-separated in "$1/task-N": workdir, log, name, number of environment
# entries, the entries (NAME=value), then the argument vector. Nothing is evaluated.
batch=$1
attempt=$2
id=${SLURM_ARRAY_TASK_ID:?not started as a Slurm array task}
fields=()
while IFS= read -r -d '' field; do fields+=("$field"); done < "$batch/task-$id"
if [ "${#fields[@]}" -lt 5 ]; then
  echo "fracpipe runner: malformed task file $batch/task-$id" >&2
  exit 120
fi
workdir=${fields[0]}
log=${fields[1]}
name=${fields[2]}
nenv=${fields[3]}
for ((k = 0; k < nenv; k++)); do export -- "${fields[4 + k]}"; done
argv=("${fields[@]:4+nenv}")
start=${EPOCHREALTIME/,/.}
{
  printf '[fracpipe queue] %s attempt %s in %s on %s (slurm %s_%s):' "$name" "$attempt" \
    "$workdir" "$(hostname)" "$SLURM_ARRAY_JOB_ID" "$id"
  printf ' %q' "${argv[@]}"
  printf '\n'
} >> "$log"
if mkdir -p -- "$workdir" && cd -- "$workdir"; then
  "${argv[@]}" < /dev/null >> "$log" 2>&1
  rc=$?
else
  echo "[fracpipe queue] $name: cannot enter workdir $workdir" >> "$log"
  rc=126
fi
end=${EPOCHREALTIME/,/.}
echo "[fracpipe queue] $name attempt $attempt ended: exit code $rc" >> "$log"
printf '%s %s %s\n' "$rc" "$start" "$end" > "$batch/exit-$id.$attempt.tmp" &&
  mv -f -- "$batch/exit-$id.$attempt.tmp" "$batch/exit-$id.$attempt"
exit "$rc"
)RUNNER";

std::string read_text(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f << text;
  if (!f) throw common::RunError("slurm queue: cannot write " + p.string());
}

bool terminal_state(const std::string& s) {
  static const std::set<std::string> kEnded = {
      "COMPLETED", "FAILED",   "CANCELLED",     "TIMEOUT",      "NODE_FAIL", "PREEMPTED",
      "BOOT_FAIL", "DEADLINE", "OUT_OF_MEMORY", "SPECIAL_EXIT", "REVOKED"};
  return kEnded.count(s) > 0;
}

// "KEY=value" of one `scontrol show job -o` line (values without spaces for the keys used).
std::string field_of(const std::string& line, const std::string& key) {
  std::size_t pos = 0;
  const std::string needle = key + "=";
  while ((pos = line.find(needle, pos)) != std::string::npos) {
    if (pos == 0 || line[pos - 1] == ' ') {
      const std::size_t b = pos + needle.size();
      return line.substr(b, line.find(' ', b) - b);
    }
    pos += needle.size();
  }
  return {};
}

bool parse_int(const std::string& s, long& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtol(s.c_str(), &end, 10);
  return end && *end == '\0';
}

class SlurmQueue : public Queue {
 public:
  explicit SlurmQueue(const QueueOptions& options) : options_(options) {}
  std::string kind() const override { return "slurm"; }
  std::vector<JobOutcome> run(const std::vector<Job>& jobs) override;

 private:
  struct Task {
    std::size_t job = 0;
    bool done = false;
    bool seen_running = false;
    Clock::time_point running_since;
    bool cancelled_for_timeout = false;
    std::string state;
    std::string slurm_exit;  // "rc:sig" from scontrol
  };
  // Runs program argv, returns (status, combined output).
  std::pair<int, std::string> command(const std::vector<std::string>& argv,
                                      const fs::path& log) const;
  long submit(const fs::path& batch, const std::vector<std::size_t>& ids, int attempt,
              const std::string& first_name) const;
  void cancel(long array_id, const std::string& what) const;

  QueueOptions options_;
  fs::path batch_;
};

std::pair<int, std::string> SlurmQueue::command(const std::vector<std::string>& argv,
                                                const fs::path& log) const {
  int status = 0;
  try {
    status = common::run_program(argv, log.string());
  } catch (const common::RunError& e) {
    throw common::RunError(std::string("slurm queue: ") + e.what() +
                           " (the slurm queue needs the Slurm client commands: Debian "
                           "package slurm-client)");
  }
  return {status, read_text(log)};
}

long SlurmQueue::submit(const fs::path& batch, const std::vector<std::size_t>& ids, int attempt,
                        const std::string& first_name) const {
  std::string array;
  // contiguous runs as ranges: "0-4,7,9-10"
  for (std::size_t k = 0; k < ids.size();) {
    std::size_t e = k;
    while (e + 1 < ids.size() && ids[e + 1] == ids[e] + 1) ++e;
    if (!array.empty()) array += ',';
    array += std::to_string(ids[k]);
    if (e > k) array += "-" + std::to_string(ids[e]);
    k = e + 1;
  }
  if (options_.width > 0) array += "%" + std::to_string(options_.width);  // throttle
  std::vector<std::string> argv = {"sbatch",
                                   "--parsable",
                                   "--array=" + array,
                                   "--job-name=fracpipe-" + first_name,
                                   "--output=" + (batch / "slurm-%A_%a.out").string(),
                                   "--chdir=" + batch.string(),
                                   "--ntasks=1"};
  if (!options_.partition.empty()) argv.push_back("--partition=" + options_.partition);
  if (options_.timeout_s > 0) {
    // A backstop only: the queue itself cancels a task at timeout_s (Slurm counts minutes).
    const long minutes = static_cast<long>(std::ceil(options_.timeout_s / 60.0)) + 1;
    argv.push_back("--time=" + std::to_string(minutes));
  }
  for (const auto& a : options_.sbatch_args) argv.push_back(a);
  argv.push_back((batch / "runner.sh").string());
  argv.push_back(batch.string());
  argv.push_back(std::to_string(attempt));
  const fs::path log = batch / ("sbatch-" + std::to_string(attempt) + ".log");
  const auto [status, text] = command(argv, log);
  // --parsable prints "jobid" or "jobid;cluster" on the last line; warnings may precede it
  long id = -1;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    long v = 0;
    if (parse_int(line.substr(0, line.find(';')), v)) id = v;
  }
  if (status != 0 || id < 0)
    throw common::RunError("slurm queue: sbatch failed (exit code " + std::to_string(status) +
                           "): " + text + " (log: " + log.string() + ")");
  return id;
}

void SlurmQueue::cancel(long array_id, const std::string& what) const {
  command({"scancel", what.empty() ? std::to_string(array_id) : what},
          batch_ / ("scancel-" + std::to_string(array_id) + ".log"));
}

std::vector<JobOutcome> SlurmQueue::run(const std::vector<Job>& jobs) {
  validate_jobs(jobs);
  std::vector<JobOutcome> out(jobs.size());
  if (jobs.empty()) return out;
  static std::atomic<int> counter{0};
  const fs::path spool = options_.spool_dir.empty()
                             ? fs::absolute(jobs[0].workdir).parent_path() / ".slurm-queue"
                             : fs::absolute(options_.spool_dir);
  batch_ = spool / ("batch-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::error_code ec;
  fs::remove_all(batch_, ec);
  fs::create_directories(batch_, ec);
  if (ec)
    throw common::RunError("slurm queue: cannot create batch folder " + batch_.string() + ": " +
                           ec.message());
  write_text(batch_ / "runner.sh", kRunner);
  fs::permissions(batch_ / "runner.sh", fs::perms::owner_all | fs::perms::group_read |
                                            fs::perms::group_exec | fs::perms::others_read |
                                            fs::perms::others_exec);
  std::string index;  // human-readable: task id, name, workdir
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const Job& job = jobs[i];
    out[i].name = job.name;
    out[i].log = fs::absolute(log_of(job)).string();
    const fs::path workdir = fs::absolute(job.workdir);
    fs::create_directories(workdir, ec);
    if (fs::path(out[i].log).has_parent_path())
      fs::create_directories(fs::path(out[i].log).parent_path(), ec);
    std::string task;
    const auto add = [&task](const std::string& f) {
      task += f;
      task += '\0';
    };
    add(workdir.string());
    add(out[i].log);
    add(job.name);
    add(std::to_string(job.env.size()));
    for (const auto& [k, v] : job.env) add(k + "=" + v);
    for (const auto& a : job.argv) add(a);
    write_text(batch_ / ("task-" + std::to_string(i)), task);
    index += std::to_string(i) + '\t' + job.name + '\t' + workdir.string() + '\n';
  }
  write_text(batch_ / "jobs.tsv", index);

  SignalGuard guard;
  std::vector<std::size_t> todo(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) todo[i] = i;
  for (int attempt = 1; attempt <= options_.retries + 1 && !todo.empty(); ++attempt) {
    const long array_id = submit(batch_, todo, attempt, jobs[todo[0]].name);
    const auto submitted = Clock::now();
    std::map<long, Task> tasks;
    for (std::size_t i : todo) {
      tasks[static_cast<long>(i)].job = i;
      ++out[i].attempts;
    }
    std::size_t left = tasks.size();
    bool failing = false;  // scontrol did not answer
    Clock::time_point failing_since;
    while (left > 0) {
      if (const int sig = SignalGuard::pending()) {
        cancel(array_id, "");
        for (auto& [id, t] : tasks)
          if (!t.done) {
            out[t.job].message = "job " + jobs[t.job].name + ": stopped by signal " +
                                 std::to_string(sig) + " to the queue (scancel " +
                                 std::to_string(array_id) + "; log: " + out[t.job].log + ")";
            append_line(out[t.job].log, "[fracpipe queue] " + out[t.job].message);
          }
        guard.finish(sig, "Slurm array " + std::to_string(array_id) + " cancelled");
      }
      sleep_s(options_.poll_s);
      const fs::path poll_log = batch_ / ("scontrol-" + std::to_string(attempt) + ".log");
      const auto [status, text] =
          command({"scontrol", "show", "job", "-o", std::to_string(array_id)}, poll_log);
      const bool purged = status != 0 && text.find("Invalid job id") != std::string::npos;
      if (status != 0 && !purged) {
        // a busy or restarting slurmctld answers late or not at all: keep polling for a
        // while before giving up on the batch
        if (!failing) failing_since = Clock::now();
        failing = true;
        if (seconds_since(failing_since) < kControllerPatienceS) continue;
        try {
          cancel(array_id, "");
        } catch (const common::RunError&) {
        }
        throw common::RunError("slurm queue: scontrol show job " + std::to_string(array_id) +
                               " failed for " + fmt_seconds(kControllerPatienceS) + ": " + text +
                               " (batch folder " + batch_.string() + ")");
      }
      failing = false;
      std::istringstream lines(text);
      for (std::string line; std::getline(lines, line);) {
        long task_id = 0;
        if (!parse_int(field_of(line, "ArrayTaskId"), task_id)) continue;  // pending range
        auto it = tasks.find(task_id);
        if (it == tasks.end()) continue;
        it->second.state = field_of(line, "JobState");
        it->second.slurm_exit = field_of(line, "ExitCode");
        if (it->second.state == "RUNNING" && !it->second.seen_running) {
          it->second.seen_running = true;
          it->second.running_since = Clock::now();
        }
      }
      for (auto& [id, t] : tasks) {
        if (t.done) continue;
        JobOutcome& o = out[t.job];
        const fs::path exit_file =
            batch_ / ("exit-" + std::to_string(id) + "." + std::to_string(attempt));
        const bool ended = fs::exists(exit_file) || terminal_state(t.state) || purged;
        if (!ended) {
          if (options_.timeout_s > 0 && t.seen_running && !t.cancelled_for_timeout &&
              seconds_since(t.running_since) > options_.timeout_s) {
            t.cancelled_for_timeout = true;
            cancel(array_id, std::to_string(array_id) + "_" + std::to_string(id));
          }
          continue;
        }
        if (!fs::exists(exit_file) && !t.cancelled_for_timeout && t.state == "COMPLETED")
          sleep_s(0.2);  // a shared file system may show the file a little later
        t.done = true;
        --left;
        o.timed_out = t.cancelled_for_timeout || t.state == "TIMEOUT";
        std::istringstream ef(read_text(exit_file));
        long rc = -1;
        double start = 0, end = 0;
        if (ef >> rc >> start >> end) {
          o.exit_code = static_cast<int>(rc);
          o.seconds = end - start;
        } else {
          // no exit file: the runner was killed (timeout, scancel, node failure)
          long code = -1, sig = 0;
          const std::string& se = t.slurm_exit;
          const auto colon = se.find(':');
          if (colon != std::string::npos && parse_int(se.substr(0, colon), code) &&
              parse_int(se.substr(colon + 1), sig) && sig > 0)
            code = 128 + sig;
          o.exit_code = static_cast<int>(code);
          o.seconds = t.seen_running ? seconds_since(t.running_since) : seconds_since(submitted);
        }
        o.ok = o.exit_code == 0 && !o.timed_out;
        if (o.ok) {
          o.message.clear();
          continue;
        }
        const std::string slurm_out =
            (batch_ / ("slurm-" + std::to_string(array_id) + "_" + std::to_string(id) + ".out"))
                .string();
        std::string why = o.timed_out ? "timed out after " + fmt_seconds(options_.timeout_s)
                                      : "exit code " + std::to_string(o.exit_code);
        if (!t.state.empty()) why += ", Slurm state " + t.state;
        o.message = "job " + jobs[t.job].name + " failed after " + std::to_string(o.attempts) +
                    " attempt(s) on Slurm (array job " + std::to_string(array_id) + " task " +
                    std::to_string(id) + "); last: " + why + " (log: " + o.log +
                    "; Slurm output: " + slurm_out + ")";
        if (o.timed_out) append_line(o.log, "[fracpipe queue] " + o.message);
      }
      if (purged) left = 0;
    }
    std::vector<std::size_t> failed;
    for (std::size_t i : todo)
      if (!out[i].ok) failed.push_back(i);
    todo = failed;
  }
  bool all_ok = true;
  for (const auto& o : out) all_ok = all_ok && o.ok;
  if (all_ok) fs::remove_all(batch_, ec);  // kept for inspection when something failed
  return out;
}

// ---------------------------------------------------------------------------------------

void check_options(const QueueOptions& o) {
  if (o.kind != "local" && o.kind != "slurm")
    throw common::InputError({}, "queue.kind",
                             "unknown queue kind '" + o.kind + "' (expected local or slurm)");
  if (o.width < 0) throw common::InputError({}, "queue.width", "must be >= 0 (0 = hardware cores)");
  if (o.retries < 0) throw common::InputError({}, "queue.retries", "must be >= 0");
  if (!(o.timeout_s >= 0) || !std::isfinite(o.timeout_s))
    throw common::InputError({}, "queue.timeout_s", "must be a finite number >= 0 (0 = none)");
  if (!(o.kill_grace_s >= 0) || !std::isfinite(o.kill_grace_s))
    throw common::InputError({}, "queue.kill_grace_s", "must be a finite number >= 0");
  if (o.kind == "slurm" && (!(o.poll_s > 0) || !std::isfinite(o.poll_s)))
    throw common::InputError({}, "queue.poll_s", "must be a finite number > 0");
}

}  // namespace detail

int hardware_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n > 0) return n;
  }
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

std::unique_ptr<Queue> make_queue(const QueueOptions& options) {
  detail::check_options(options);
  if (options.kind == "local") return std::make_unique<detail::LocalQueue>(options);
  return std::make_unique<detail::SlurmQueue>(options);
}

}  // namespace assim
