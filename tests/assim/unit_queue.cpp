// The local queue with real child processes: small sh scripts written by the tests are
// the jobs (the queue itself never goes through a shell).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "assim/queue.hpp"
#include "common/error.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;

namespace {

using fracpipe::test::slurp;

class QueueTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("fracpipe-unit-queue-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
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
    j.workdir = (dir_ / name).string();
    j.log = (dir_ / "logs" / (name + ".log")).string();
    return j;
  }
  fs::path dir_;
};

bool alive(pid_t pid) {
  return ::kill(pid, 0) == 0 || errno != ESRCH;
}

}  // namespace

TEST_F(QueueTest, RunsInWorkdirWithLogAndEnv) {
  const auto sh =
      script("ok.sh", "echo \"out $FRACPIPE_TEST_VALUE\"; echo err >&2; pwd > where.txt");
  auto j = job("a", sh);
  j.env = {{"FRACPIPE_TEST_VALUE", "x y"}};
  j.argv.push_back("arg with spaces; $(not run)");
  auto q = assim::make_queue({});
  EXPECT_EQ(q->kind(), "local");
  const auto out = q->run({j});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].ok) << out[0].message;
  EXPECT_EQ(out[0].exit_code, 0);
  EXPECT_EQ(out[0].attempts, 1);
  EXPECT_EQ(out[0].log, j.log);
  const std::string log = slurp(j.log);
  EXPECT_NE(log.find("out x y"), std::string::npos) << log;
  EXPECT_NE(log.find("err"), std::string::npos) << log;
  EXPECT_EQ(fs::canonical(slurp(fs::path(j.workdir) / "where.txt").substr(0, j.workdir.size())),
            fs::canonical(j.workdir));
}

TEST_F(QueueTest, FailsOnceThenSucceedsOnRetry) {
  // The marker file lives in the job's workdir: the first attempt creates it and fails.
  const auto sh = script("flaky.sh",
                         "if [ -f marker ]; then echo second; exit 0; fi\n"
                         "touch marker; echo first; exit 3");
  const auto out = assim::make_queue({})->run({job("flaky", sh)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].ok) << out[0].message;
  EXPECT_EQ(out[0].attempts, 2);
  EXPECT_EQ(out[0].exit_code, 0);
  EXPECT_TRUE(out[0].message.empty());
  const std::string log = slurp(out[0].log);  // appended across attempts
  EXPECT_NE(log.find("first"), std::string::npos);
  EXPECT_NE(log.find("second"), std::string::npos);
  EXPECT_NE(log.find("attempt 1 ended: exit code 3"), std::string::npos) << log;
}

TEST_F(QueueTest, PersistentFailureIsAnOutcomeNamingTheLog) {
  const auto sh = script("bad.sh", "echo broken; exit 5");
  assim::QueueOptions o;
  o.retries = 2;
  const auto out = assim::make_queue(o)->run({job("bad", sh)});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].ok);
  EXPECT_EQ(out[0].attempts, 3);
  EXPECT_EQ(out[0].exit_code, 5);
  EXPECT_NE(out[0].message.find(out[0].log), std::string::npos) << out[0].message;
  EXPECT_NE(out[0].message.find("exit code 5"), std::string::npos) << out[0].message;
}

TEST_F(QueueTest, TimeoutKillsTheWholeProcessGroup) {
  // The job starts a grandchild; the timeout must reach it too.
  const auto sh = script("slow.sh", "sleep 30 & echo $! > child.pid; wait");
  assim::QueueOptions o;
  o.retries = 0;
  o.timeout_s = 0.5;
  const auto t0 = std::chrono::steady_clock::now();
  const auto out = assim::make_queue(o)->run({job("slow", sh)});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].ok);
  EXPECT_TRUE(out[0].timed_out);
  EXPECT_EQ(out[0].exit_code, 128 + SIGTERM);
  EXPECT_EQ(out[0].attempts, 1);
  std::printf("timed-out attempt: %.3f s in the queue, %.3f s wall\n", out[0].seconds, wall);
  EXPECT_LT(wall, 5.0);  // 0.5 s timeout + kill; far below the 30 s sleep
  EXPECT_NE(out[0].message.find("timed out"), std::string::npos) << out[0].message;
  const pid_t child = std::stoi(slurp(dir_ / "slow" / "child.pid"));
  for (int i = 0; i < 200 && alive(child); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_FALSE(alive(child)) << "grandchild " << child << " survived the timeout";
}

TEST_F(QueueTest, WidthIsRespected) {
  // Each job records its start and end; the largest number of overlapping intervals is
  // the concurrency the queue actually allowed.
  const auto sh = script("span.sh", "date +%s.%N > start; sleep 0.3; date +%s.%N > end");
  for (int width : {1, 2, 3}) {
    std::vector<assim::Job> jobs;
    for (int i = 0; i < 6; ++i) {
      auto j = job("w" + std::to_string(width) + "-" + std::to_string(i), sh);
      jobs.push_back(j);
    }
    assim::QueueOptions o;
    o.width = width;
    const auto out = assim::make_queue(o)->run(jobs);
    std::vector<std::pair<double, int>> events;
    for (const auto& j : jobs) {
      events.push_back({std::stod(slurp(fs::path(j.workdir) / "start")), +1});
      events.push_back({std::stod(slurp(fs::path(j.workdir) / "end")), -1});
    }
    std::sort(events.begin(), events.end());  // an end sorts before a start at a tie
    int now = 0, peak = 0;
    for (const auto& e : events) peak = std::max(peak, now += e.second);
    for (const auto& r : out) EXPECT_TRUE(r.ok) << r.message;
    EXPECT_EQ(peak, width) << "width " << width;
  }
}

TEST_F(QueueTest, OutcomesInJobOrder) {
  std::vector<assim::Job> jobs;
  for (int i = 0; i < 4; ++i) {
    // the first job ends last
    const auto sh = script("o" + std::to_string(i) + ".sh",
                           "sleep 0." + std::to_string(4 - i) + "; exit " + std::to_string(i));
    jobs.push_back(job("o" + std::to_string(i), sh));
  }
  assim::QueueOptions o;
  o.width = 4;
  o.retries = 0;
  const auto out = assim::make_queue(o)->run(jobs);
  ASSERT_EQ(out.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(out[i].name, jobs[i].name);
    EXPECT_EQ(out[i].exit_code, i);
    EXPECT_EQ(out[i].ok, i == 0);
  }
}

TEST_F(QueueTest, MissingProgramIsAFailedOutcome) {
  assim::Job j;
  j.name = "missing";
  j.argv = {"fracpipe-no-such-program", "x"};
  j.workdir = (dir_ / "missing").string();
  const auto out = assim::make_queue({})->run({j});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].ok);
  EXPECT_EQ(out[0].attempts, 1);  // not retried: it cannot appear between attempts
  EXPECT_EQ(out[0].exit_code, -1);
  EXPECT_EQ(out[0].log, (fs::path(j.workdir) / "missing.log").string());
  EXPECT_NE(out[0].message.find("fracpipe-no-such-program"), std::string::npos) << out[0].message;
  EXPECT_NE(out[0].message.find(out[0].log), std::string::npos) << out[0].message;
  EXPECT_NE(slurp(out[0].log).find("cannot start"), std::string::npos);
}

TEST_F(QueueTest, BadOptionsAndJobListsAreInputErrors) {
  assim::QueueOptions o;
  o.kind = "pbs";
  EXPECT_THROW(assim::make_queue(o), common::InputError);
  o = {};
  o.width = -1;
  EXPECT_THROW(assim::make_queue(o), common::InputError);
  o = {};
  o.timeout_s = -2;
  EXPECT_THROW(assim::make_queue(o), common::InputError);
  const auto sh = script("t.sh", "true");
  auto q = assim::make_queue({});
  EXPECT_THROW(q->run({job("a", sh), job("a", sh)}), common::InputError);
  auto empty = job("e", sh);
  empty.argv.clear();
  EXPECT_THROW(q->run({empty}), common::InputError);
  EXPECT_TRUE(q->run({}).empty());
}

TEST_F(QueueTest, TerminatedParentLeavesNoOrphans) {
  // A child process of the test runs a queue; SIGTERM to it must stop its running job
  // (and the job's own child) before it dies of the signal.
  const auto sh = script("long.sh", "echo $$ > job.pid; sleep 30 & echo $! > child.pid; wait");
  const auto j = job("long", sh);
  const pid_t parent = ::fork();
  ASSERT_GE(parent, 0);
  if (parent == 0) {
    assim::QueueOptions o;
    o.kill_grace_s = 1;
    assim::make_queue(o)->run({j});
    ::_exit(0);  // not reached when the signal works
  }
  const fs::path child_pid = fs::path(j.workdir) / "child.pid";
  for (int i = 0; i < 500 && (!fs::exists(child_pid) || fs::file_size(child_pid) == 0); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(child_pid));
  const pid_t job_pid = std::stoi(slurp(fs::path(j.workdir) / "job.pid"));
  const pid_t grandchild = std::stoi(slurp(child_pid));
  ASSERT_EQ(::kill(parent, SIGTERM), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(parent, &status, 0), parent);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
  for (int i = 0; i < 300 && (alive(job_pid) || alive(grandchild)); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_FALSE(alive(job_pid)) << "job " << job_pid << " outlived the queue";
  EXPECT_FALSE(alive(grandchild)) << "job's child " << grandchild << " outlived the queue";
  EXPECT_NE(slurp(j.log).find("stopped by signal 15"), std::string::npos) << slurp(j.log);
}

namespace {
volatile sig_atomic_t g_caller_saw = 0;
extern "C" void caller_handler(int sig) {
  g_caller_saw = sig;
}
}  // namespace

TEST_F(QueueTest, CallersOwnHandlerRunsAndRunThrows) {
  // With a SIGINT handler of the caller's (e.g. a main that checkpoints), the queue stops
  // its jobs, the caller's handler runs, and run() throws RunError instead of the process
  // dying. Exit codes of the forked child: 3 = as expected, 4 = no exception, 5 = handler
  // not called, 6 = the job still running.
  const auto sh = script("long.sh", "echo $$ > job.pid; exec sleep 30");
  const auto j = job("long", sh);
  const pid_t parent = ::fork();
  ASSERT_GE(parent, 0);
  if (parent == 0) {
    struct sigaction sa {};
    sa.sa_handler = caller_handler;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    try {
      assim::make_queue({})->run({j});
      ::_exit(4);
    } catch (const common::RunError& e) {
      if (g_caller_saw != SIGINT) ::_exit(5);
      const pid_t job_pid = std::stoi(slurp(fs::path(j.workdir) / "job.pid"));
      ::_exit(alive(job_pid) ? 6 : 3);
    }
  }
  const fs::path pid_file = fs::path(j.workdir) / "job.pid";
  for (int i = 0; i < 500 && (!fs::exists(pid_file) || fs::file_size(pid_file) == 0); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_TRUE(fs::exists(pid_file));
  ASSERT_EQ(::kill(parent, SIGINT), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(parent, &status, 0), parent);
  ASSERT_TRUE(WIFEXITED(status)) << "status " << status;
  EXPECT_EQ(WEXITSTATUS(status), 3);
}
