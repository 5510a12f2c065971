// The slurm queue against a real Slurm (22.05 on Debian 12) that the test starts on
// loopback by itself (tests/assim/slurm/loopback.hpp): munged, slurmctld, slurmd.
// Skipped only when the Slurm or munge programs are not installed; when they are and the
// cluster does not come up, the test fails and prints the daemons' logs.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "assim/queue.hpp"
#include "assim/slurm/loopback.hpp"
#include "common/error.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;

namespace {

using fracpipe::test::slurp;

class SlurmQueueTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!fracpipe::test::LoopbackSlurm::installed()) return;
    root_ = fs::temp_directory_path() / ("fracpipe-slurm-" + std::to_string(::getpid()));
    cluster_ = new fracpipe::test::LoopbackSlurm(root_ / "cluster");
    try {
      const auto t0 = std::chrono::steady_clock::now();
      cluster_->start();
      std::printf("loopback Slurm up in %.1f s (%s)\n",
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                  cluster_->dir().c_str());
    } catch (const std::exception& e) {
      start_error_ = e.what();
    }
  }
  static void TearDownTestSuite() {
    if (cluster_) {
      cluster_->stop();  // the daemons go, whatever happened
      if (!::testing::UnitTest::GetInstance()->Failed()) fs::remove_all(root_);
      delete cluster_;
      cluster_ = nullptr;
    }
  }
  void SetUp() override {
    if (!fracpipe::test::LoopbackSlurm::installed())
      GTEST_SKIP() << "Slurm is not installed (needs slurmctld, slurmd, sbatch, scontrol, "
                      "scancel: Debian packages slurm-wlm and munge)";
    ASSERT_TRUE(start_error_.empty()) << "the loopback Slurm cluster did not start:\n"
                                      << start_error_;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = root_ / info->name();
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (HasFailure() && cluster_) std::printf("%s\n", cluster_->logs().c_str());
  }
  fs::path script(const std::string& name, const std::string& body) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << "#!/bin/sh\n" << body << "\n";
    return p;
  }
  assim::Job job(const std::string& name, const fs::path& sh) {
    assim::Job j;
    j.name = name;
    j.argv = {"sh", sh.string()};
    j.workdir = (dir_ / "members" / name).string();
    j.log = (dir_ / "members" / name / "run.log").string();
    return j;
  }

  static inline fs::path root_;
  static inline fracpipe::test::LoopbackSlurm* cluster_ = nullptr;
  static inline std::string start_error_;
  fs::path dir_;
};

}  // namespace

TEST_F(SlurmQueueTest, SmallEnsembleWithOneFlakyMember) {
  const auto ok = script("ok.sh", "echo \"member $MEMBER in $(pwd)\" > result.txt");
  const auto flaky = script("flaky.sh",
                            "if [ -f marker ]; then echo done > result.txt; exit 0; fi\n"
                            "touch marker; echo 'first attempt fails'; exit 3");
  const auto bad = script("bad.sh", "echo 'always broken'; exit 7");
  // Arguments that a shell would expand, split or reject arrive unchanged.
  const auto args = script("args.sh",
                           "for a in \"$@\"; do printf '%s\\n--\\n' \"$a\"; done > "
                           "args.txt");
  std::vector<assim::Job> jobs;
  for (int i = 0; i < 3; ++i) {
    auto j = job("member-" + std::to_string(i), ok);
    j.env = {{"MEMBER", std::to_string(i)}};
    jobs.push_back(j);
  }
  jobs.push_back(job("member-flaky", flaky));
  jobs.push_back(job("member-bad", bad));
  auto a = job("member-args", args);
  const std::vector<std::string> tricky = {"two words", "$(touch pwned)", "it's; `x` \"q\"",
                                           "line1\nline2", "*"};
  a.argv.insert(a.argv.end(), tricky.begin(), tricky.end());
  jobs.push_back(a);

  assim::QueueOptions o;
  o.kind = "slurm";
  o.poll_s = 0.25;
  o.retries = 1;
  o.width = 2;  // sbatch --array=0-5%2
  o.spool_dir = (dir_ / "spool").string();
  auto q = assim::make_queue(o);
  EXPECT_EQ(q->kind(), "slurm");
  const auto t0 = std::chrono::steady_clock::now();
  const auto out = q->run(jobs);
  std::printf("slurm batch of %zu jobs (one retried, one failing twice): %.1f s\n", jobs.size(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  ASSERT_EQ(out.size(), jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) EXPECT_EQ(out[i].name, jobs[i].name);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(out[i].ok) << out[i].message;
    EXPECT_EQ(out[i].attempts, 1);
    EXPECT_EQ(out[i].exit_code, 0);
    EXPECT_EQ(slurp(fs::path(jobs[i].workdir) / "result.txt"),
              "member " + std::to_string(i) + " in " + jobs[i].workdir + "\n");
  }
  EXPECT_TRUE(out[3].ok) << out[3].message;
  EXPECT_EQ(out[3].attempts, 2);
  EXPECT_NE(slurp(out[3].log).find("first attempt fails"), std::string::npos);
  EXPECT_FALSE(out[4].ok);
  EXPECT_EQ(out[4].attempts, 2);
  EXPECT_EQ(out[4].exit_code, 7);
  EXPECT_NE(out[4].message.find(out[4].log), std::string::npos) << out[4].message;
  EXPECT_TRUE(out[5].ok) << out[5].message;
  std::string expected;
  for (const auto& t : tricky) expected += t + "\n--\n";
  EXPECT_EQ(slurp(fs::path(jobs[5].workdir) / "args.txt"), expected);
  EXPECT_FALSE(fs::exists(fs::path(jobs[5].workdir) / "pwned"));
}

TEST_F(SlurmQueueTest, TimeoutCancelsTheTask) {
  const auto slow = script("slow.sh", "echo started; sleep 60");
  assim::QueueOptions o;
  o.kind = "slurm";
  o.poll_s = 0.25;
  o.retries = 0;
  o.timeout_s = 2;
  o.spool_dir = (dir_ / "spool").string();
  const auto t0 = std::chrono::steady_clock::now();
  const auto out = assim::make_queue(o)->run({job("slow", slow)});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("timed-out slurm job came back after %.1f s\n", wall);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].ok);
  EXPECT_TRUE(out[0].timed_out);
  EXPECT_EQ(out[0].attempts, 1);
  EXPECT_LT(wall, 30.0);  // 2 s limit + scheduling + KillWait=2 in the loopback slurm.conf
  EXPECT_NE(out[0].message.find("timed out"), std::string::npos) << out[0].message;
}

TEST_F(SlurmQueueTest, SbatchMissingIsARunError) {
  const char* path = std::getenv("PATH");
  const std::string saved = path ? path : "";
  ::setenv("PATH", "/nonexistent", 1);
  assim::QueueOptions o;
  o.kind = "slurm";
  o.spool_dir = (dir_ / "spool").string();
  const auto sh = script("t.sh", "true");
  EXPECT_THROW(assim::make_queue(o)->run({job("x", sh)}), common::RunError);
  ::setenv("PATH", saved.c_str(), 1);
}

TEST_F(SlurmQueueTest, TerminatedParentCancelsItsArray) {
  // A child process of the test runs the slurm queue; SIGTERM to it must scancel the
  // running array task before it dies of the signal, so nothing keeps running on the
  // cluster.
  const auto slow = script("long.sh", "echo $$ > job.pid; sleep 60");
  const auto j = job("long", slow);
  const pid_t parent = ::fork();
  ASSERT_GE(parent, 0);
  if (parent == 0) {
    assim::QueueOptions o;
    o.kind = "slurm";
    o.poll_s = 0.25;
    o.spool_dir = (dir_ / "spool").string();
    assim::make_queue(o)->run({j});
    ::_exit(0);  // not reached when the signal works
  }
  const fs::path pid_file = fs::path(j.workdir) / "job.pid";
  for (int i = 0; i < 3000 && (!fs::exists(pid_file) || fs::file_size(pid_file) == 0); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(pid_file)) << "the job did not start within 30 s";
  const pid_t job_pid = std::stoi(slurp(pid_file));
  ASSERT_EQ(::kill(parent, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(parent, &status, 0), parent);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
  // scancel: SIGTERM to the task, SIGKILL after KillWait (2 s in the loopback slurm.conf)
  bool gone = false;
  for (int i = 0; i < 150 && !gone; ++i) {
    gone = ::kill(job_pid, 0) != 0;
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_TRUE(gone) << "the Slurm task (pid " << job_pid << ") outlived the queue";
  EXPECT_NE(slurp(j.log).find("stopped by signal 15"), std::string::npos) << slurp(j.log);
}
