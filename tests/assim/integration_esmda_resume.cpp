// [integration] ES-MDA checkpoint and resume with members as real processes on the local
// queue: cases/ch7/esmda.yaml made small (8 members, 10 + 4 days, 3 assimilations, the true
// hypothesis), killed (SIGKILL) during the second assimilation, then `assim resume`: every
// assim.h5 dataset and the summary (apart from `seconds`) identical to an uninterrupted run.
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
#include "support/h5_compare.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using fracpipe::test::expect_same_h5;
using fracpipe::test::run_process;
using fracpipe::test::slurp;

namespace {
const std::string kExe = std::string(FRACPIPE_BINARY_DIR) + "/assim/assim";

}  // namespace

TEST(AssimEsmdaResume, KillDuringAnAssimilationAndResumeGivesTheSameResult) {
  const fs::path d = fs::temp_directory_path() / "assim_integration_esmda_resume";
  fs::remove_all(d);
  fs::create_directories(d);
  std::string t = slurp(std::string(FRACPIPE_SOURCE_DIR) + "/cases/ch7/esmda.yaml");
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"members: 40", "members: 8"},
           {"cycles: 30\n  forecast_cycles: 30", "cycles: 10\n  forecast_cycles: 4"},
           {"kind: inline", "kind: local"},
           {"esmda_iterations: 4", "esmda_iterations: 3"}}) {
    ASSERT_NE(t.find(from), std::string::npos) << from;
    t = std::regex_replace(t, std::regex(from), to);
  }
  t = std::regex_replace(t, std::regex("  - \\{name: h2_up[^\n]*\n"), "");
  // 0.1 s per member: an assimilation of 8 members on 2 cores lasts > 0.4 s, so the kill
  // lands inside one; the delay changes no number.
  std::ofstream(d / "case.yaml") << t << "testing:\n  member_delay: 0.1 s\n";
  ASSERT_EQ(run_process(
                {kExe, "run", (d / "case.yaml").string(), "--out", (d / "ref").string(), "--quiet"},
                d / "ref.out", d / "ref.out"),
            0)
      << slurp(d / "ref.out");
  pid_t pid = 0;
  std::vector<std::string> argv{
      kExe, "run", (d / "case.yaml").string(), "--out", (d / "cut").string(), "--quiet"};
  std::vector<char*> args;
  for (auto& s : argv) args.push_back(s.data());
  args.push_back(nullptr);
  ASSERT_EQ(posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ), 0);
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(d / "cut/checkpoint/cycles/0.h5")) {  // the first assimilation is done
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(120));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_FALSE(fs::exists(d / "cut/checkpoint/cycles/1.h5"));  // killed inside the second
  ASSERT_FALSE(fs::exists(d / "cut/summary.json"));
  ASSERT_EQ(run_process({kExe, "resume", (d / "cut").string(), "--quiet"}, d / "resume.out",
                        d / "resume.out"),
            0)
      << slurp(d / "resume.out");
  expect_same_h5((d / "ref/assim.h5").string(), (d / "cut/assim.h5").string(), 15);
  auto a = nlohmann::json::parse(slurp(d / "ref/summary.json"));
  auto b = nlohmann::json::parse(slurp(d / "cut/summary.json"));
  EXPECT_EQ(a["method"], "esmda");
  a.erase("seconds");
  b.erase("seconds");
  EXPECT_EQ(a, b);
  fs::remove_all(d);
}
