// `fracsim run` stopped by SIGTERM (what a Slurm time limit sends before SIGKILL): the run
// rolls back the step under way, writes result.h5, result.xdmf and summary.json of the steps
// accepted before, says so in stop_reason, and exits 128 + 15, also when the signal comes
// twice at once. A long KGD run (kgd_small.yaml
// to 2 000 s in 1 s steps, about a minute here) is signalled once its time steps have begun.
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/process.hpp"
#include "kgd_common.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kFracsim = FRACPIPE_BINARY_DIR "/fracsim/fracsim";

std::string read_all(const fs::path& p) {
  std::ifstream f(p);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// Starts the long KGD run into test-tmp/integration_interrupt/TAG, sends SIGTERM `signals`
// times 1 ms apart once its time steps run, and checks the interrupted run's outputs.
void interrupt_and_check(const std::string& tag, int signals) {
  const fs::path dir = fs::path(FRACPIPE_BINARY_DIR) / "test-tmp" / "integration_interrupt" / tag;
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string text = read_all(FRACPIPE_SOURCE_DIR "/cases/verification/kgd_small.yaml");
  text = kgd::replace_line(text, "time:", "time: {end: 2000 s, step: 1 s, max_step: 1 s}");
  const fs::path scene = dir / "kgd_long.yaml", out = dir / "out", log = dir / "fracsim.log";
  std::ofstream(scene) << text;

  common::SpawnOptions so;
  so.log_path = log.string();
  const pid_t pid = common::spawn_program(
      {kFracsim, "run", scene.string(), "--out", out.string(), "--verbose"}, so);
  // Signal once the coupled loop runs (its first coupling iteration is logged), within 120 s.
  const auto start = std::chrono::steady_clock::now();
  std::optional<int> status;
  while (read_all(log).find("round 0, iteration 0") == std::string::npos) {
    status = common::try_wait(pid);
    ASSERT_FALSE(status) << "fracsim ended before it was signalled:\n" << read_all(log);
    ASSERT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(120)) << read_all(log);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_EQ(::kill(pid, SIGTERM), 0);
  const auto signalled = std::chrono::steady_clock::now();
  for (int k = 1; k < signals; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    ::kill(pid, SIGTERM);  // may find it gone
  }
  const int code = common::wait_program(pid);
  const double wait_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
  const std::string log_text = read_all(log);
  EXPECT_EQ(code, 128 + SIGTERM) << log_text;
  // Threshold: Slurm's default KillWait is 30 s; one coupling iteration here takes
  // milliseconds, so the stop comes long before.
  EXPECT_LT(wait_s, 30.0);

  ASSERT_TRUE(fs::exists(out / "summary.json")) << log_text;
  EXPECT_TRUE(fs::exists(out / "result.h5"));
  EXPECT_TRUE(fs::exists(out / "result.xdmf"));
  const nlohmann::json s = nlohmann::json::parse(read_all(out / "summary.json"));
  const std::string reason = s.at("stop_reason");
  EXPECT_EQ(reason.rfind("interrupted by signal 15 at t = ", 0), 0u) << reason;
  const double end = s.at("end_time_s");
  EXPECT_GE(end, 0.0);
  EXPECT_LT(end, 2000.0);
  EXPECT_LE(s.at("mass_balance_relative_error").get<double>(), 1e-8);
  std::printf("%d SIGTERM: stopped %.3f s after the first at t = %.1f s of 2000 s: %s\n", signals,
              wait_s, end, reason.c_str());
}

}  // namespace

TEST(Interrupt, SigtermWritesTheAcceptedStepsAndExits143) {
  interrupt_and_check("once", 1);
}

// coreutils `timeout` signals the command and then its process group: two SIGTERMs at once.
// They are one request (a repeat within 2 s of the first); before, the first handler reset
// itself and the second killed the run without outputs (1 of 6 runs under `timeout`).
TEST(Interrupt, TwoSigtermsAtOnceAreOneRequest) {
  interrupt_and_check("twice", 2);
}
