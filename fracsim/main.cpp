// fracsim: thin main. Parses the command line, calls the library, reports errors
// (exit 2: invalid input, exit 1: failure while running, 128 + signal: stopped by SIGINT or
// SIGTERM after writing the steps accepted so far).
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <iostream>

#include <spdlog/sinks/sink.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "common/error.hpp"
#include "common/log.hpp"
#include "common/version.hpp"
#include "fracsim/run.hpp"
#include "fracsim/scene.hpp"

// SIGINT and SIGTERM (a Slurm time limit sends SIGTERM, then SIGKILL after KillWait): the
// first asks the run to stop and write what it has (fracsim::request_stop). A repeat within
// kRepeatWindowNs of the first is the same request: coreutils `timeout` signals the command
// and then its whole process group, so the command gets its signal twice at once (measured:
// with the handler reset by the first, `timeout -s TERM 4 fracsim run ...` lost every output
// in 1 of 6 runs, and a 12-minute full-resolution run lost its). A signal after that window
// ends the process at once, as a user pressing Ctrl-C again expects. Async-signal-safe:
// clock_gettime, a lock-free atomic and _exit.
constexpr long long kRepeatWindowNs = 2'000'000'000LL;
std::atomic<long long> first_stop_ns{0};
static_assert(std::atomic<long long>::is_always_lock_free);

extern "C" void on_stop_signal(int sig) {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  const long long now = static_cast<long long>(ts.tv_sec) * 1'000'000'000LL + ts.tv_nsec + 1;
  long long first = 0;
  if (first_stop_ns.compare_exchange_strong(first, now)) {
    fracsim::request_stop(sig);
    return;
  }
  if (now - first >= kRepeatWindowNs) _exit(128 + sig);
}

void install_stop_handlers() {
  for (int sig : {SIGINT, SIGTERM}) {
    struct sigaction current {};
    sigaction(sig, nullptr, &current);
    if (current.sa_handler == SIG_IGN) continue;  // an ignored signal stays ignored
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    sigaction(sig, &sa, nullptr);
  }
}

int main(int argc, char** argv) {
  CLI::App app{"fracsim: 2D dual-lattice DEM hydraulic fracture simulator"};
  app.set_version_flag("--version", std::string("fracsim ") + common::version());
  app.require_subcommand(1);
  std::string scene_path, out_dir;
  bool quiet = false, verbose = false;
  int threads = 1;
  auto* run = app.add_subcommand(
      "run", "Simulate a scene and write DIR/result.h5, result.xdmf, summary.json");
  run->add_option("scene", scene_path, "Scene YAML")->required();
  run->add_option("--out", out_dir, "Output folder")->required();
  run->add_option("--threads", threads, "Threads (reserved; the solvers are single-threaded)");
  run->add_flag("--quiet", quiet, "Warnings and errors only");
  run->add_flag("--verbose", verbose,
                "Debug messages too: the effective configuration and every flow-mechanics "
                "coupling iteration (pressure change, wet throats, fracture volume)")
      ->excludes("--quiet");
  auto* check = app.add_subcommand("check", "Validate a scene without running it");
  check->add_option("scene", scene_path, "Scene YAML")->required();
  auto* keys = app.add_subcommand("keys", "Print the scene key reference (markdown)");
  CLI11_PARSE(app, argc, argv);

  common::setup_logging("fracsim", quiet);
  if (verbose) {
    for (auto& sink : spdlog::default_logger()->sinks()) sink->set_level(spdlog::level::debug);
    spdlog::set_level(spdlog::level::debug);
  }
  try {
    if (keys->parsed()) {
      std::cout << fracsim::scene_schema().reference_markdown("fracsim scene keys");
      return 0;
    }
    const fracsim::Scene scene = fracsim::load_scene(scene_path);
    if (check->parsed()) {
      std::cout << scene_path << ": valid scene\n";
      return 0;
    }
    spdlog::info("fracsim {} scene {} seed {}", common::version(), scene_path, scene.seed);
    spdlog::debug("effective configuration:\n{}", scene.effective);
    fracsim::RunOptions opt;
    opt.quiet = quiet;
    install_stop_handlers();
    const fracsim::RunResult r = fracsim::run_to_folder(scene, out_dir, opt);
    // Interrupted: the outputs are written (their stop_reason says so); exit as a process
    // ended by that signal would, 128 + signal.
    if (const int sig = fracsim::stop_requested();
        sig && r.stop_reason.rfind("interrupted", 0) == 0)
      return 128 + sig;
    return 0;
  } catch (const common::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "fracsim: error: " << e.what() << "\n";
    return 1;
  }
}
