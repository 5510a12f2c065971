// [integration, slow] OPM case checkpoint and resume: cases/spe9/reduced.yaml (8 members
// on OPM Flow, 2 assimilations) killed (SIGKILL) during the second assimilation, then
// `assim resume`: every assim.h5 dataset and the summary (apart from `seconds`) identical
// to an uninterrupted run (flow is deterministic with one thread per member). The same for
// cases/spe9/enkf.yaml (sequential EnKF, killed during the second cycle, whose members
// restart from the updated states the checkpoint holds).
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include <nlohmann/json.hpp>

#include "common/h5.hpp"
#include "common/process.hpp"
#include "support/h5_compare.hpp"
#include "support/opm.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using fracpipe::test::expect_same_h5;
using fracpipe::test::run_process;
using fracpipe::test::slurp;

namespace {
const std::string kExe = std::string(FRACPIPE_BINARY_DIR) + "/assim/assim";

using fracpipe::test::have_flow;

void kill_and_resume(const std::string& case_name, const std::string& method) {
  const fs::path d = fs::temp_directory_path() / ("assim_integration_spe9_resume_" + method);
  fs::remove_all(d);
  fs::create_directories(d);
  const std::string c = std::string(FRACPIPE_SOURCE_DIR) + "/cases/spe9/" + case_name;
  ASSERT_EQ(run_process({kExe, "run", c, "--out", (d / "ref").string(), "--quiet"}, d / "ref.out",
                        d / "ref.out"),
            0)
      << slurp(d / "ref.out");
  pid_t pid = 0;
  std::vector<std::string> argv{kExe, "run", c, "--out", (d / "cut").string(), "--quiet"};
  std::vector<char*> args;
  for (auto& s : argv) args.push_back(s.data());
  args.push_back(nullptr);
  ASSERT_EQ(posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ), 0);
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(d / "cut/checkpoint/iterations/0.h5")) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    ASSERT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(600));
  }
  std::this_thread::sleep_for(std::chrono::seconds(3));  // members of the second are running
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_FALSE(fs::exists(d / "cut/checkpoint/iterations/1.h5"));
  ASSERT_FALSE(fs::exists(d / "cut/summary.json"));
  // SIGKILL of the driver leaves its running flow members alive (docs/assim-queue.md); let
  // them end before resuming into the same member folders.
  std::this_thread::sleep_for(std::chrono::seconds(20));
  ASSERT_EQ(run_process({kExe, "resume", (d / "cut").string(), "--quiet"}, d / "resume.out",
                        d / "resume.out"),
            0)
      << slurp(d / "resume.out");
  expect_same_h5((d / "ref/assim.h5").string(), (d / "cut/assim.h5").string(), 8);
  auto a = nlohmann::json::parse(slurp(d / "ref/summary.json"));
  auto b = nlohmann::json::parse(slurp(d / "cut/summary.json"));
  EXPECT_EQ(a["forward"], "opm");
  EXPECT_EQ(a["method"], method);
  a.erase("seconds");
  b.erase("seconds");
  EXPECT_EQ(a, b);
  fs::remove_all(d);
}

}  // namespace

TEST(AssimOpmResume, KillDuringAnAssimilationAndResumeGivesTheSameResult) {
  if (!have_flow()) GTEST_SKIP() << "OPM Flow (flow) not installed";
  kill_and_resume("reduced.yaml", "esmda");
}

TEST(AssimOpmResume, SequentialEnkfKilledDuringTheSecondCycleResumesToTheSameResult) {
  if (!have_flow()) GTEST_SKIP() << "OPM Flow (flow) not installed";
  kill_and_resume("enkf.yaml", "enkf");
}
