#pragma once
#include <chrono>
#include <string>
#include <utility>
#include <vector>

#include <spdlog/spdlog.h>

namespace common {

// Configures the default spdlog logger: messages to stderr ("[fracsim] info: ...") and,
// when `log_file` is not empty, also to that file. `quiet` keeps warnings and errors only.
void setup_logging(const std::string& program, bool quiet, const std::string& log_file = "");
// True after setup_logging(..., quiet = true); Progress stays silent then.
bool logging_quiet();

// One-line progress on stderr for long work: "step 120/400, t = 3.2 s, 45 it/s, ~6 s left".
// Redraws at most every 0.5 s with '\r' on a terminal, a plain line every 10 s otherwise;
// silent when logging is quiet.
class Progress {
 public:
  Progress(std::string what, long total);
  void update(long done, const std::string& extra = "");
  void finish();
  ~Progress();

 private:
  std::string what_;
  long total_;
  long done_ = 0;
  bool finished_ = false;
  bool drawn_ = false;  // something was printed
  std::chrono::steady_clock::time_point start_, last_;
  bool tty_;
};

// Wall-clock phase timer: accumulates seconds per named phase ("genesis", "mechanics").
class PhaseTimer {
 public:
  class Scope {
   public:
    Scope(PhaseTimer& t, std::string name);
    ~Scope();

   private:
    PhaseTimer& t_;
    std::string name_;
    std::chrono::steady_clock::time_point start_;
  };
  Scope scope(const std::string& name) { return Scope(*this, name); }
  void add(const std::string& name, double seconds);
  double get(const std::string& name) const;  // 0 when never timed
  const std::vector<std::pair<std::string, double>>& all() const { return phases_; }

 private:
  std::vector<std::pair<std::string, double>> phases_;  // in first-use order
};

}  // namespace common
