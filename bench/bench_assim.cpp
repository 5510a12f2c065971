// bench_assim: what the EnKF costs and what ensemble size buys (issue 5, benchmark).
//   1. analysis time vs state size n and ensemble size N (6 data: exact; 300 data: svd)
//   2. forward-run throughput of the local queue: the same member jobs at width 1 and 2
//   3. accuracy vs cost on the chapter 7 case (accurate fracture knowledge, members inline):
//      parameter RMS and wall time vs N (20, 50, 100, 200) and vs the number of assimilated
//      data sets (10, 30, 100 cycles, N = 100)
// Usage: bench_assim OUTDIR   (writes OUTDIR/*.csv; prints markdown tables)
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <thread>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "assim/driver.hpp"
#include "assim/enkf.hpp"
#include "assim/forward.hpp"
#include "assim/queue.hpp"
#include "common/fs.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

static double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: bench_assim OUTDIR [--quick]\n";
    return 2;
  }
  const std::string out = argv[1];
  const bool quick = argc > 2 && std::string(argv[2]) == "--quick";
  fs::create_directories(out);
  spdlog::set_level(spdlog::level::warn);

  // 1. analysis time
  {
    std::ofstream csv(out + "/update_time.csv");
    csv << "n,N,nd,solve,rank,seconds\n";
    std::cout << "| state size n | members N | data | solve | rank | update (ms) "
                 "|\n|---|---|---|---|---|---|\n";
    for (int n : {1000, 10000, 100000})
      for (int N : {20, 50, 100, 200})
        for (int nd : {6, 300}) {
          assim::Rng rng({1, static_cast<std::uint64_t>(n), static_cast<std::uint64_t>(N)});
          const Eigen::MatrixXd X0 = rng.normal_matrix(n + nd, N);
          const Eigen::VectorXd r = Eigen::VectorXd::Constant(nd, 0.5);
          const Eigen::MatrixXd D =
              assim::perturb_observations(Eigen::VectorXd::Zero(nd), r, N, 1.0, rng);
          std::vector<double> ts;
          assim::AnalysisReport rep;
          for (int rep_i = 0; rep_i < 5; ++rep_i) {
            Eigen::MatrixXd X = X0;
            const auto t0 = Clock::now();
            rep = assim::enkf_analysis(X, D, r);
            ts.push_back(since(t0));
          }
          std::sort(ts.begin(), ts.end());
          csv << n << "," << N << "," << nd << "," << rep.solve << "," << rep.rank << "," << ts[2]
              << "\n";
          std::cout << fmt::format("| {} | {} | {} | {} | {} | {:.3g} |\n", n, N, nd, rep.solve,
                                   rep.rank, 1e3 * ts[2]);
        }
  }

  const std::string ch7 =
      common::read_file(std::string(FRACPIPE_SOURCE_DIR) + "/cases/ch7/accurate.yaml");
  auto variant = [&](int members, int cycles, const std::string& queue) {
    std::string t =
        std::regex_replace(ch7, std::regex("members: 200"), fmt::format("members: {}", members));
    t = std::regex_replace(t, std::regex("cycles: 100\n  forecast_cycles: 100"),
                           fmt::format("cycles: {}\n  forecast_cycles: 0", cycles));
    t = std::regex_replace(t, std::regex("kind: local"), "kind: " + queue);
    const std::string p = fmt::format("{}/ch7_{}_{}_{}.yaml", out, members, cycles, queue);
    std::ofstream(p) << t;
    return p;
  };

  // 2. local queue throughput: 48 member jobs (one ch7 cycle each), width 1 then 2
  {
    const std::string exe = fs::absolute(fs::path(argv[0]).parent_path() / "assim").string();
    const std::string dir = out + "/pool";
    fs::remove_all(dir);
    const std::string cfg = variant(4, 1, "local");
    const assim::Case c = assim::load_case(cfg, false);
    std::vector<assim::Job> jobs;
    const int count = quick ? 16 : 48;
    for (int j = 0; j < count; ++j) {
      assim::MemberInput in;
      in.cycles = 100;  // 100 backward-Euler steps: a member of a few tens of ms
      in.ln_k = Eigen::VectorXd::Constant(c.cells(), 3.0);
      in.pressure = Eigen::VectorXd::Constant(c.cells(), c.initial_pressure);
      const std::string md = fs::absolute(fmt::format("{}/{}", dir, j)).string();
      assim::write_member_input(md, fs::absolute(cfg).string(), in);
      jobs.push_back({fmt::format("m{}", j), {exe, "member", md}, md, md + "/log"});
    }
    std::ofstream csv(out + "/pool.csv");
    csv << "width,jobs,seconds,jobs_per_s\n";
    std::cout << "\n| queue width | jobs | wall (s) | jobs/s |\n|---|---|---|---|\n";
    double t1 = 0, t2 = 0;
    for (int width : {1, 2}) {
      assim::QueueOptions qo;
      qo.width = width;
      auto q = assim::make_queue(qo);
      const auto t0 = Clock::now();
      const auto res = q->run(jobs);
      const double t = since(t0);
      for (const auto& r : res)
        if (!r.ok) std::cerr << "job failed: " << r.message << "\n";
      (width == 1 ? t1 : t2) = t;
      csv << width << "," << count << "," << t << "," << count / t << "\n";
      std::cout << fmt::format("| {} | {} | {:.2f} | {:.1f} |\n", width, count, t, count / t);
    }
    std::cout << fmt::format("parallel efficiency on 2: {:.0f}%\n", 100 * t1 / (2 * t2));
  }

  // 3. accuracy vs cost
  {
    std::ofstream csv(out + "/accuracy.csv");
    csv << "members,cycles,data,seconds,parameter_rms,open_fracture_error,data_rms\n";
    std::cout << "\n| members | cycles | data | wall (s) | parameter RMS | open-fracture ln k "
                 "error | re-run data RMS (sd) |\n|---|---|---|---|---|---|---|\n";
    std::vector<std::pair<int, int>> runs = {{20, 100},  {50, 100}, {100, 100},
                                             {200, 100}, {100, 10}, {100, 30}};
    if (quick) runs = {{20, 10}, {50, 10}};
    for (const auto& [N, K] : runs) {
      const std::string cfg = variant(N, K, "inline");
      const std::string dir = fmt::format("{}/run_{}_{}", out, N, K);
      fs::remove_all(dir);
      const auto t0 = Clock::now();
      const auto s = assim::run_case(cfg, dir, "");
      const double t = since(t0);
      const auto& h = s["hypotheses"][0];
      csv << N << "," << K << "," << 6 * K << "," << t << "," << s["parameter_rms_final"] << ","
          << h["open_fracture_error_final"] << "," << h["rms"] << "\n";
      std::cout << fmt::format("| {} | {} | {} | {:.1f} | {:.3f} | {:.3f} | {:.3f} |\n", N, K,
                               6 * K, t, s["parameter_rms_final"].get<double>(),
                               h["open_fracture_error_final"].get<double>(),
                               h["rms"].get<double>());
      if (N == 20 && K == (quick ? 10 : 100))
        std::cout << fmt::format(
            "(prior: parameter RMS {:.3f}, open-fracture error {:.3f}, data "
            "RMS {:.3f})\n",
            s["parameter_rms_initial"].get<double>(),
            h["open_fracture_error_initial"].get<double>(), s["data_rms_initial"].get<double>());
    }
  }
  return 0;
}
