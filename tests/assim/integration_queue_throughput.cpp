// Throughput of the local queue on CPU-bound jobs: width 1 against width 2 in one run,
// parallel efficiency = T(width 1) / (2 T(width 2)). Prints the numbers (recorded in
// docs/assim-queue.md with machine and command).
//
// The jobs are awk loops (pure CPU, no I/O, a few MB of memory), calibrated to about
// 0.4 s of CPU each. Each width is measured twice, interleaved (1, 2, 1, 2) so that
// a change in the machine's load hits both, and the fastest run of each counts.
//
// Two assertions, for two different things:
//  - occupancy: the fraction of width x T during which the pool had a job process alive,
//    T the time from run()'s start to the last job's start (the outcomes' spawn-to-reap
//    intervals, cut at T). Until then every slot has a job to run, so what is missing is the
//    queue's own overhead (workdir and log, spawn, reap, polling): >= 0.9. After T a slot
//    idles while the last jobs run, by as much as the jobs' times scatter on the loaded
//    machine: that tail is printed with the whole run's occupancy, not asserted (measured
//    in CI, 2026-12-21, ctest -j2: 0.861 over the whole width-2 run, which failed the
//    floor when it counted the tail).
//  - parallel efficiency: the goal is >= 90 % (DESIGN 7, issue 5) and the measured value
//    is recorded in the docs; the assertion is a lenient floor of 0.6 because this test
//    runs on a 2-core machine shared with other developers' builds and tests. A value
//    below 0.6 (0.5 = no speed-up at all) means the pool did not run jobs side by side.
//    When the machine is so busy that the width-2 jobs got less than 80 % of each core
//    (children's CPU time / (2 x wall)), wall time measures the load and not the pool:
//    the floor is then not asserted and the test says so (the occupancy still is).
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "assim/queue.hpp"

namespace fs = std::filesystem;

namespace {

constexpr int kJobs = 6;
constexpr int kRounds = 2;
constexpr double kJobSeconds = 0.4;  // CPU seconds per job
// The efficiency floor is only meaningful when the jobs had the cores: asserted when the
// width-2 jobs got at least this share of each core.
constexpr double kIdleShare = 0.8;
// The pool's overhead, 5-13 ms per job measured (PerJobOverheadOfTheLocalPool), against
// jobs of 0.2-2 s wall, plus the idle slot while the last job of an uneven wave runs
// alone (job times scatter on the loaded machine): 0.9. Measured 0.96-0.999.
constexpr double kOccupancyFloor = 0.9;
constexpr double kEfficiencyFloor = 0.6;  // lenient: shared machine, see above

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double children_cpu_s() {
  rusage ru{};
  getrusage(RUSAGE_CHILDREN, &ru);
  return ru.ru_utime.tv_sec + ru.ru_stime.tv_sec +
         1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

struct PoolRun {
  double wall = 0, occupancy = 0, cpu = 0;
  double whole = 0;  // occupancy over the whole run, the tail included
};

class Throughput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fracpipe-queue-throughput-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    script_ = dir_ / "burn.sh";
    std::ofstream(script_)
        << "#!/bin/sh\n"
           "awk -v n=\"$1\" 'BEGIN { s = 0; for (i = 0; i < n; i++) s += i * 0.5; "
           "print s }'\n";
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  PoolRun run(int width, long n, int round) {
    std::vector<assim::Job> jobs;
    for (int i = 0; i < kJobs; ++i) {
      assim::Job j;
      j.name = "w" + std::to_string(width) + "-r" + std::to_string(round) + "-" + std::to_string(i);
      j.argv = {"sh", script_.string(), std::to_string(n)};
      j.workdir = (dir_ / j.name).string();
      jobs.push_back(j);
    }
    assim::QueueOptions o;
    o.width = width;
    o.retries = 0;
    const double cpu0 = children_cpu_s();
    const double t0 = now_s();
    const auto out = assim::make_queue(o)->run(jobs);
    PoolRun r;
    r.wall = now_s() - t0;
    r.cpu = children_cpu_s() - cpu0;
    double busy = 0, last_start = 0;
    for (const auto& o : out) {
      EXPECT_TRUE(o.ok) << o.message;
      EXPECT_GE(o.started_s, 0) << o.name;
      busy += o.seconds;
      last_start = std::max(last_start, o.started_s);
    }
    r.whole = busy / (width * r.wall);
    double busy_before = 0;  // of the spawn-to-reap intervals, the part before last_start
    for (const auto& o : out)
      busy_before += std::max(0.0, std::min(o.started_s + o.seconds, last_start) - o.started_s);
    r.occupancy = last_start > 0 ? busy_before / (width * last_start) : 1.0;
    return r;
  }

  fs::path dir_, script_;
};

}  // namespace

TEST_F(Throughput, LocalPoolWidthOneVersusTwo) {
  // calibrate n by CPU time (not wall time, which the machine's load inflates)
  long n = 2000000;
  {
    const PoolRun probe = run(1, n, 100);
    n = static_cast<long>(n * kJobSeconds / std::max(probe.cpu / kJobs, 1e-3));
  }
  PoolRun best1, best2;
  best1.wall = best2.wall = 1e300;
  for (int round = 0; round < kRounds; ++round) {
    for (int width : {1, 2}) {
      const PoolRun r = run(width, n, round);
      std::printf(
          "round %d width %d: wall %.3f s, occupancy %.3f until the last start (%.3f over the "
          "whole run), children CPU %.3f s\n",
          round, width, r.wall, r.occupancy, r.whole, r.cpu);
      PoolRun& best = width == 1 ? best1 : best2;
      if (r.wall < best.wall) best = r;
    }
  }
  const double efficiency = best1.wall / (2 * best2.wall);
  const double share1 = best1.cpu / (1 * best1.wall), share2 = best2.cpu / (2 * best2.wall);
  std::printf("jobs %d x ~%.2f s CPU (awk n=%ld); hardware_cores %d\n", kJobs, kJobSeconds, n,
              assim::hardware_cores());
  std::printf("width 1: %.3f s; width 2: %.3f s; speed-up %.3f; parallel efficiency %.1f %%\n",
              best1.wall, best2.wall, best1.wall / best2.wall, 100 * efficiency);
  std::printf(
      "occupancy until the last start (queue overhead): width 1 %.3f, width 2 %.3f; over the "
      "whole run: %.3f, %.3f\n",
      best1.occupancy, best2.occupancy, best1.whole, best2.whole);
  std::printf(
      "CPU the jobs got per core of the pool: width 1 %.3f, width 2 %.3f "
      "(below 1: other processes took the cores)\n",
      share1, share2);
  EXPECT_GE(best1.occupancy, kOccupancyFloor);
  EXPECT_GE(best2.occupancy, kOccupancyFloor);
  if (share2 < kIdleShare) {
    std::printf(
        "parallel efficiency NOT asserted: the width-2 jobs got only %.0f %% of each "
        "core (the machine is busy with other work), so wall time measures the load, "
        "not the pool\n",
        100 * share2);
    return;
  }
  EXPECT_GE(efficiency, kEfficiencyFloor)
      << "the width-2 pool was barely faster than width 1 although the cores were free; "
         "the jobs did not run side by side";
}

TEST_F(Throughput, PerJobOverheadOfTheLocalPool) {
  // 200 jobs that do nothing (`true`) at width 2: what the pool costs per job (workdir,
  // log header and footer, posix_spawn, reap, 5 ms polling). Floor: 50 ms per job, far
  // above the measured value even on the loaded machine; forward runs take seconds.
  constexpr int kN = 200;
  constexpr double kMaxPerJobS = 0.05;
  std::vector<assim::Job> jobs;
  for (int i = 0; i < kN; ++i) {
    assim::Job j;
    j.name = "t" + std::to_string(i);
    j.argv = {"true"};
    j.workdir = (dir_ / "trivial" / j.name).string();
    jobs.push_back(j);
  }
  assim::QueueOptions o;
  o.width = 2;
  const double t0 = now_s();
  const auto out = assim::make_queue(o)->run(jobs);
  const double wall = now_s() - t0;
  for (const auto& r : out) ASSERT_TRUE(r.ok) << r.message;
  std::printf("%d trivial jobs at width 2: %.3f s, %.2f ms per job, %.0f jobs/s\n", kN, wall,
              1e3 * wall / kN, kN / wall);
  EXPECT_LE(wall / kN, kMaxPerJobS);
}
