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
                std::vector<JobOutcome>& out, int sig);

  QueueOptions options_;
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
                          std::vector<JobOutcome>& out, int sig) {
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
        o.message = "job " + jobs[it->job].name + ": stopped by signal " + std::to_string(sig) +
                    " to the queue (log: " + o.log + ")";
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
      stop_all(running, jobs, out, sig);
      guard.finish(sig, std::to_string(n) + " running job(s) stopped");
    }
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
  }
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
  throw common::InputError({}, "queue.kind", "slurm queue: not implemented yet");
}

}  // namespace assim
