// [integration] Reliability of the driver with members as real processes on the local
// queue (the `assim` executable, its hidden `member` subcommand):
//   - kill the run (SIGKILL) in the middle of a cycle, `assim resume`: the same assim.h5
//     datasets and summary numbers as an uninterrupted run, bit for bit;
//   - a forward model failing for 10% of the members: the run finishes, summary lists them;
//   - bad input: a located error, exit 2, nothing written.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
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

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("assim_reliability_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// The chapter 7 reduced case made small: `members`, `cycles` + `forecast` days, local queue.
std::string small_case(int members, int cycles, int forecast, const std::string& extra = "",
                       bool three_hypotheses = false) {
  std::string t = slurp(std::string(FRACPIPE_SOURCE_DIR) + "/cases/ch7/reduced.yaml");
  t = std::regex_replace(t, std::regex("members: 40"), "members: " + std::to_string(members));
  t = std::regex_replace(
      t, std::regex("cycles: 30\n  forecast_cycles: 30"),
      "cycles: " + std::to_string(cycles) + "\n  forecast_cycles: " + std::to_string(forecast));
  t = std::regex_replace(t, std::regex("kind: inline"), "kind: local");
  if (!three_hypotheses)  // keep the first (true) hypothesis only
    t = t.substr(0, t.find("  - {name: h2_up"));
  return t + extra;
}

void write(const fs::path& p, const std::string& s) {
  std::ofstream(p) << s;
}

}  // namespace

TEST(AssimReliability, KillMidCycleAndResumeGivesTheSameResult) {
  const fs::path d = scratch("resume");
  // 0.05 s per member: a cycle of 6 members x 3 hypotheses on 2 cores lasts > 0.6 s, so the
  // kill lands inside a cycle; the delay does not change any number.
  write(d / "case.yaml", small_case(6, 5, 2, "testing:\n  member_delay: 0.05 s\n", true));
  ASSERT_EQ(run_process(
                {kExe, "run", (d / "case.yaml").string(), "--out", (d / "ref").string(), "--quiet"},
                d / "ref.out", d / "ref.out"),
            0)
      << slurp(d / "ref.out");
  // Interrupted run: SIGKILL once cycle 2 is checkpointed (i.e. during cycle 3).
  pid_t pid = 0;
  std::vector<std::string> argv{
      kExe, "run", (d / "case.yaml").string(), "--out", (d / "cut").string(), "--quiet"};
  std::vector<char*> args;
  for (auto& s : argv) args.push_back(s.data());
  args.push_back(nullptr);
  ASSERT_EQ(posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ), 0);
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(d / "cut/checkpoint/cycles/2.h5")) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(120));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_FALSE(fs::exists(d / "cut/summary.json"));  // nothing looks finished
  ASSERT_EQ(run_process({kExe, "resume", (d / "cut").string(), "--quiet"}, d / "resume.out",
                        d / "resume.out"),
            0)
      << slurp(d / "resume.out");
  expect_same_h5((d / "ref/assim.h5").string(), (d / "cut/assim.h5").string(), 20);
  auto a = nlohmann::json::parse(slurp(d / "ref/summary.json"));
  auto b = nlohmann::json::parse(slurp(d / "cut/summary.json"));
  a.erase("seconds");
  b.erase("seconds");
  EXPECT_EQ(a, b);
}

TEST(AssimReliability, TenPercentFailingMembersAreLeftOutAndListed) {
  const fs::path d = scratch("fail");
  write(d / "case.yaml", small_case(20, 3, 2, "testing:\n  fail_members: \"3,7\"\n"));
  ASSERT_EQ(run_process(
                {kExe, "run", (d / "case.yaml").string(), "--out", (d / "out").string(), "--quiet"},
                d / "out.txt", d / "out.txt"),
            0)
      << slurp(d / "out.txt");
  const auto s = nlohmann::json::parse(slurp(d / "out/summary.json"));
  // 2 members, each failing in cycle 0 after its retry
  ASSERT_EQ(s["failed_members"].size(), 2u) << s["failed_members"].dump(2);
  for (const auto& f : s["failed_members"]) {
    EXPECT_TRUE(f["member"] == 3 || f["member"] == 7);
    EXPECT_EQ(f["cycle"], 0);
    EXPECT_NE(f["exit_code"], 0);
    EXPECT_TRUE(fs::exists(f["log"].get<std::string>())) << f["log"];
  }
  for (const auto& h : s["hypotheses"]) EXPECT_EQ(h["members_alive"], 18);
  // Below the minimum fraction the run stops with exit 1 and says why.
  write(d / "case2.yaml", small_case(10, 2, 0, "testing:\n  fail_members: \"1,2,3\"\n"));
  EXPECT_EQ(run_process({kExe, "run", (d / "case2.yaml").string(), "--out", (d / "out2").string(),
                         "--quiet"},
                        d / "out2.txt", d / "out2.txt"),
            1);
  EXPECT_NE(slurp(d / "out2.txt").find("min_member_fraction"), std::string::npos)
      << slurp(d / "out2.txt");
  EXPECT_FALSE(fs::exists(d / "out2/summary.json"));
}

TEST(AssimReliability, BadInputIsALocatedErrorWithExit2AndNothingWritten) {
  const fs::path d = scratch("bad");
  const std::string base = small_case(10, 2, 1);
  struct Bad {
    std::string name, from, to, expect;
  };
  const std::vector<Bad> cases = {
      {"missing_observations", "  enabled: true", "  enabled: false", "observations.file"},
      {"ensemble_of_one", "members: 10", "members: 1", "ensemble.members"},
      {"negative_variance", "  ln_k_sd: 0.2\n", "  ln_k_sd: -0.2\n", "prior.ln_k_sd"},
      {"negative_noise", "pressure_sd: 10 psi", "pressure_sd: -10 psi", "observations.pressure_sd"},
      {"well_outside", "cell: \"20,20\"", "cell: \"21,20\"", "wells[3].cell"},
  };
  for (const auto& c : cases) {
    const std::string text = std::regex_replace(base, std::regex(c.from), c.to);
    ASSERT_NE(text, base) << c.name;
    write(d / (c.name + ".yaml"), text);
    const fs::path out = d / ("out_" + c.name);
    EXPECT_EQ(run_process({kExe, "run", (d / (c.name + ".yaml")).string(), "--out", out.string()},
                          d / (c.name + ".txt"), d / (c.name + ".txt")),
              2)
        << c.name << ": " << slurp(d / (c.name + ".txt"));
    const std::string msg = slurp(d / (c.name + ".txt"));
    EXPECT_NE(msg.find(c.name + ".yaml:"), std::string::npos) << msg;  // file and line
    EXPECT_NE(msg.find(c.expect), std::string::npos) << msg;
    EXPECT_FALSE(fs::exists(out)) << c.name;
    std::cout << c.name << ": " << msg;
  }
  // Observations whose wells do not match the case's.
  write(d / "obs.csv", "time_s,W1,W2,W3,W4,W5,WX\n86400,1,2,3,4,5,6\n172800,1,2,3,4,5,6\n");
  const std::string with_file = std::regex_replace(
      std::regex_replace(base, std::regex("  enabled: true"), "  enabled: false"),
      std::regex("observations:\n"), "observations:\n  file: obs.csv\n");
  write(d / "mismatch.yaml", with_file);
  EXPECT_EQ(run_process({kExe, "run", (d / "mismatch.yaml").string(), "--out",
                         (d / "out_mismatch").string()},
                        d / "mismatch.txt", d / "mismatch.txt"),
            2);
  const std::string msg = slurp(d / "mismatch.txt");
  std::cout << "mismatched wells: " << msg;
  EXPECT_NE(msg.find("obs.csv:1: observations.file"), std::string::npos) << msg;
  EXPECT_NE(msg.find("WX"), std::string::npos) << msg;
  EXPECT_FALSE(fs::exists(d / "out_mismatch"));
  // A missing observation file.
  write(d / "missing.yaml", std::regex_replace(with_file, std::regex("obs.csv"), "nope.csv"));
  EXPECT_EQ(run_process(
                {kExe, "run", (d / "missing.yaml").string(), "--out", (d / "out_missing").string()},
                d / "missing.txt", d / "missing.txt"),
            2)
      << slurp(d / "missing.txt");
  EXPECT_NE(slurp(d / "missing.txt").find("nope.csv"), std::string::npos);
}
