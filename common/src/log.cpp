#include "common/log.hpp"

#include <unistd.h>

#include <cstdio>
#include <memory>

#include <fmt/format.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>

#include "common/error.hpp"

namespace common {
namespace {
bool g_quiet = false;

std::string format_duration(double s) {
  if (s < 90) return fmt::format("{:.0f} s", s);
  if (s < 90 * 60) return fmt::format("{:.1f} min", s / 60);
  return fmt::format("{:.1f} h", s / 3600);
}
}  // namespace

void setup_logging(const std::string& program, bool quiet, const std::string& log_file) {
  g_quiet = quiet;
  std::string prog;
  for (char c : program) prog += c == '%' ? std::string("%%") : std::string(1, c);
  std::vector<spdlog::sink_ptr> sinks;
  auto err = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
  err->set_pattern("[" + prog + "] %^%l%$: %v");
  err->set_level(quiet ? spdlog::level::warn : spdlog::level::info);
  sinks.push_back(err);
  if (!log_file.empty()) {
    try {
      auto file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(log_file, true);
      file->set_pattern("%Y-%m-%d %H:%M:%S.%e [" + prog + "] %l: %v");
      file->set_level(spdlog::level::info);
      sinks.push_back(file);
    } catch (const spdlog::spdlog_ex& e) {
      throw RunError("cannot open log file " + log_file + ": " + e.what());
    }
  }
  auto logger = std::make_shared<spdlog::logger>(program, sinks.begin(), sinks.end());
  logger->set_level(spdlog::level::info);
  logger->flush_on(spdlog::level::info);
  spdlog::set_default_logger(logger);
}

bool logging_quiet() {
  return g_quiet;
}

// ---- Progress ----------------------------------------------------------------------------

Progress::Progress(std::string what, long total)
    : what_(std::move(what)),
      total_(total),
      start_(std::chrono::steady_clock::now()),
      last_(start_),
      tty_(isatty(2) == 1) {}

namespace {
std::string progress_line(const std::string& what, long done, long total, const std::string& extra,
                          double elapsed) {
  std::string s = what + " " + std::to_string(done);
  if (total > 0) s += "/" + std::to_string(total);
  if (!extra.empty()) s += ", " + extra;
  if (elapsed > 0 && done > 0) {
    const double rate = done / elapsed;
    s += fmt::format(", {:.3g} it/s", rate);
    if (total > done) s += ", ~" + format_duration((total - done) / rate) + " left";
  }
  return s;
}
}  // namespace

void Progress::update(long done, const std::string& extra) {
  done_ = done;
  if (g_quiet || finished_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (tty_ ? 0.5 : 10.0)) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const std::string line = progress_line(what_, done, total_, extra, elapsed);
  if (tty_)
    std::fprintf(stderr, "\r%s\033[K", line.c_str());
  else
    std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (g_quiet || !drawn_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::string line = what_ + " " + std::to_string(done_);
  if (total_ > 0) line += "/" + std::to_string(total_);
  line += ", done in " + format_duration(elapsed);
  if (tty_)
    std::fprintf(stderr, "\r%s\033[K\n", line.c_str());
  else
    std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

Progress::~Progress() {
  finish();
}

// ---- PhaseTimer --------------------------------------------------------------------------

PhaseTimer::Scope::Scope(PhaseTimer& t, std::string name)
    : t_(t), name_(std::move(name)), start_(std::chrono::steady_clock::now()) {}

PhaseTimer::Scope::~Scope() {
  t_.add(name_, std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
}

void PhaseTimer::add(const std::string& name, double seconds) {
  for (auto& [n, s] : phases_)
    if (n == name) {
      s += seconds;
      return;
    }
  phases_.emplace_back(name, seconds);
}

double PhaseTimer::get(const std::string& name) const {
  for (const auto& [n, s] : phases_)
    if (n == name) return s;
  return 0.0;
}

}  // namespace common
