// Forward-model cost (issue 4): the built-in Darcy model against OpenFOAM's
// fracpipeDarcyFoam (through the runner, flow/openfoam.hpp) on one heterogeneous 200 m x
// 200 m x 5 m reservoir discretised with 20x20, 100x100 and 200x200 cells, an injector
// under rate control and a producer under BHP control, 20 steps of 1 h, all in one process;
// then OPM Flow on the SPE9 deck.
//
//   bench_forward [--sizes 20,100,200] [--steps 20] [--repeat 1] [--spe9 DIR] [--no-opm]
//                 [--foam-solver GAMG|PCG] [--write-interval N]
//
// (GAMG, the runner's default, stalls at maxIter 10000 from 100x100 on: docs/benchmarks.md
// section 3; a write interval > 1 compares the final pressures only.)
// Per size: built-in wall time (model construction + run), OpenFOAM wall time of the whole
// run_case (write case + solver process + read results) and of the solver process alone,
// and the max relative difference of the two models: cell pressures (scaled by the largest
// pressure change), well rates and BHPs (scaled by the injected rate / the largest BHP
// change). OpenFOAM's per-launch overhead is the wall time of `fracpipeDarcyFoam -help` and
// of a 1x1x1 case of one step (both timed through the runner's own process launcher).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/fs.hpp"
#include "common/process.hpp"
#include "flow/builtin.hpp"
#include "flow/grid.hpp"
#include "flow/openfoam.hpp"
#include "flow/opm.hpp"

namespace fs = std::filesystem;
namespace foam = flow::openfoam;

namespace {

constexpr double kSide = 200.0;   // m
constexpr double kH = 5.0;        // m
constexpr double kP0 = 2.0e7;     // Pa
constexpr double kDt = 3600.0;    // s
constexpr double kRate = 2.0e-4;  // m^3/s injected
constexpr double kBhp = 1.8e7;    // Pa, producer

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string load() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

std::vector<int> parse_list(const std::string& s) {
  std::vector<int> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::atoi(item.c_str()));
  return v;
}

std::string temp_dir(const std::string& tag) {
  std::string pattern =
      (fs::temp_directory_path() / ("fracpipe-bench-" + tag + "-XXXXXX")).string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

// The field of tests/flow/integration_openfoam.cpp as a function of position (x, y in
// units of its 10 m cells), so every resolution samples the same reservoir: two decades
// of smooth variation, ky = kx / 2, and a 1e-11 m^2 streak at y in [100, 110) m,
// x in [40, 160) m.
flow::Grid reservoir(int n) {
  const double d = kSide / n;
  flow::Grid g = flow::Grid::uniform(n, n, 1, d, d, kH, 1e-13, 0.2);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int c = g.index(i, j, 0);
      const double x = (i + 0.5) * d / 10.0 - 0.5, y = (j + 0.5) * d / 10.0 - 0.5;
      const double s = std::sin(0.7 * x) * std::cos(0.45 * y);
      g.kx[c] = 1e-13 * std::pow(10.0, s);
      g.ky[c] = 0.5 * g.kx[c];
      g.kz[c] = 0.1 * g.kx[c];
      g.porosity[c] = 0.15 + 0.05 * std::cos(0.3 * x + 0.2 * y);
      const double yc = (j + 0.5) * d, xc = (i + 0.5) * d;
      if (yc >= 100 && yc < 110 && xc >= 40 && xc < 160) g.kx[c] = g.ky[c] = 1e-11;
    }
  return g;
}

flow::Fluid fluid() {
  flow::Fluid f;
  f.viscosity = 1e-3;
  f.total_compressibility = 1e-9;
  f.reference_pressure = kP0;
  return f;
}

// Injector at (35, 45) m, producer at (165, 155) m: cells (3, 4) and (16, 15) at 20x20.
std::vector<flow::Well> wells(int n) {
  const double d = kSide / n;
  auto cell = [&](double x) { return std::min(n - 1, static_cast<int>(x / d)); };
  flow::Well inj;
  inj.name = "INJ";
  inj.completions = {{cell(35), cell(45), 0, 0.0}};
  inj.control = flow::WellControl::kRate;
  inj.target = kRate;
  flow::Well prod;
  prod.name = "PROD";
  prod.completions = {{cell(165), cell(155), 0, 0.0}};
  prod.control = flow::WellControl::kBhp;
  prod.target = kBhp;
  prod.radius = 0.05;  // r_eq = 0.198 dx = 0.198 m at 200x200
  inj.radius = 0.05;
  return {inj, prod};
}

// Largest "No Iterations N" of the solver log (OpenFOAM's linear solver per step).
int max_iterations(const std::string& log) {
  int m = 0;
  const std::string key = "No Iterations ";
  for (size_t at = log.find(key); at != std::string::npos; at = log.find(key, at + 1))
    m = std::max(m, std::atoi(log.c_str() + at + key.size()));
  return m;
}

struct Diff {
  double pressure = 0, rate = 0, bhp = 0;
};

Diff compare(const flow::Series& a, const flow::Series& b) {
  Diff d;
  const size_t steps = std::min(a.pressure.size(), b.pressure.size());
  double dp_scale = 0, bhp_scale = 0;
  for (size_t s = 0; s < steps; ++s)
    for (double p : a.pressure[s]) dp_scale = std::max(dp_scale, std::abs(p - kP0));
  for (const auto& w : a.bhp)
    for (double p : w) bhp_scale = std::max(bhp_scale, std::abs(p - kP0));
  for (size_t s = 0; s < steps; ++s)  // no pressures from OpenFOAM unless written every step
    for (size_t c = 0; c < a.pressure[s].size(); ++c)
      d.pressure = std::max(d.pressure, std::abs(a.pressure[s][c] - b.pressure[s][c]) / dp_scale);
  for (size_t w = 0; w < a.rate.size(); ++w)
    for (size_t s = 0; s < std::min(a.rate[w].size(), b.rate[w].size()); ++s) {
      d.rate = std::max(d.rate, std::abs(a.rate[w][s] - b.rate[w][s]) / kRate);
      d.bhp = std::max(d.bhp, std::abs(a.bhp[w][s] - b.bhp[w][s]) / bhp_scale);
    }
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes = {20, 100, 200};
  int steps = 20, repeat = 1;
  bool opm = true;
  foam::Options foam_options;  // GAMG, tolerance 1e-10, a time folder every step
  std::string spe9 = "data/opm-data/spe9";
  for (int k = 1; k < argc; ++k) {
    const std::string s = argv[k];
    const bool has = k + 1 < argc;
    if (s == "--sizes" && has) {
      sizes = parse_list(argv[++k]);
    } else if (s == "--steps" && has) {
      steps = std::atoi(argv[++k]);
    } else if (s == "--repeat" && has) {
      repeat = std::atoi(argv[++k]);
    } else if (s == "--spe9" && has) {
      spe9 = argv[++k];
    } else if (s == "--foam-solver" && has) {
      foam_options.linear_solver = argv[++k];
    } else if (s == "--write-interval" && has) {
      foam_options.write_interval = std::atoi(argv[++k]);
    } else if (s == "--no-opm") {
      opm = false;
    } else {
      std::fprintf(stderr,
                   "usage: bench_forward [--sizes 20,100,200] [--steps N] "
                   "[--repeat N] [--spe9 DIR] [--no-opm] [--foam-solver GAMG|PCG] "
                   "[--write-interval N]\n");
      return 2;
    }
  }
  std::printf("load %s; OpenFOAM %s, write interval %d\n", load().c_str(),
              foam_options.linear_solver.c_str(), foam_options.write_interval);
  const std::string solver = foam::solver_path();
  const bool have_foam = !solver.empty() && fs::exists(solver);
  std::printf("solver %s\n", have_foam ? solver.c_str() : "(not built)");

  // ---- OpenFOAM per-launch overhead ----
  if (have_foam) {
    const std::string dir = temp_dir("launch");
    for (int r = 0; r < 3; ++r) {
      auto t0 = Clock::now();
      common::run_program({solver, "-help"}, dir + "/log.help",
                          {{"WM_PROJECT_DIR", foam::project_dir()}});
      const double help = since(t0);
      foam::Case c;
      c.grid = flow::Grid::uniform(1, 1, 1, 10, 10, 5, 1e-13, 0.2);
      c.fluid = fluid();
      c.dt = kDt;
      c.steps = 1;
      t0 = Clock::now();
      foam::Options o;
      o.linear_solver = "PCG";  // GAMG needs more than one cell
      foam::run_case(dir + "/trivial", c, o, false);
      const double trivial = since(t0);
      std::printf("launch: -help %.3f s, 1-cell 1-step run_case (PCG) %.3f s  [load %s]\n", help,
                  trivial, load().c_str());
    }
    fs::remove_all(dir);
  }

  // ---- built-in vs OpenFOAM ----
  std::printf(
      "\n| cells | steps | built-in | OpenFOAM run_case | solver process | ratio | "
      "max iters/step | max rel diff p | rate | BHP | load |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
  const std::vector<double> dts(steps, kDt);
  for (int n : sizes) {
    for (int r = 0; r < repeat; ++r) {
      const flow::Grid g = reservoir(n);
      auto t0 = Clock::now();
      flow::BuiltinModel model(g, fluid(), wells(n));
      const flow::Series b = model.run(dts, true);
      const double t_builtin = since(t0);
      double t_foam = NAN, t_proc = NAN;
      int iters = 0;
      Diff d{NAN, NAN, NAN};
      if (have_foam) {
        const std::string dir = temp_dir("fwd");
        foam::Case c;
        c.grid = g;
        c.fluid = fluid();
        c.wells = wells(n);
        c.dt = kDt;
        c.steps = steps;
        t0 = Clock::now();
        foam::write_case(dir, c, foam_options);
        const foam::RunInfo info = foam::run(dir);
        const flow::Series f = foam::read_results(dir, foam_options.write_interval == 1);
        t_foam = since(t0);
        t_proc = info.seconds;
        iters = max_iterations(common::read_file(info.log));  // info.log is the path
        d = compare(b, f);
        if (f.pressure.empty()) {  // only the last time folder: compare the final pressures
          const std::vector<double> pf =
              foam::read_scalar_field(dir, foam::time_folders(dir).back(), "p");
          double scale = 0, diff = 0;
          for (size_t c = 0; c < pf.size(); ++c) {
            scale = std::max(scale, std::abs(b.pressure.back()[c] - kP0));
            diff = std::max(diff, std::abs(b.pressure.back()[c] - pf[c]));
          }
          d.pressure = diff / scale;
        }
        fs::remove_all(dir);
      }
      std::printf(
          "| %dx%d | %d | %.3f s | %.3f s | %.3f s | %.0fx | %d | %.1e | %.1e | %.1e | %s |\n", n,
          n, steps, t_builtin, t_foam, t_proc, t_foam / t_builtin, iters, d.pressure, d.rate, d.bhp,
          load().c_str());
      std::fflush(stdout);
    }
  }

  // ---- OPM Flow, SPE9 ----
  if (opm) {
    const std::string dir = temp_dir("spe9");
    fs::copy(spe9, dir + "/deck", fs::copy_options::recursive);
    const auto t0 = Clock::now();
    const flow::opm::FlowRun run = flow::opm::run_flow(dir + "/deck/SPE9.DATA", dir + "/out");
    const double t = since(t0);
    const flow::opm::Summary sm(run.summary);
    const std::vector<double> time = sm.get("TIME");
    // SPE9's SUMMARY has FOPR but no FOPT: integrate it (trapezoid) for a sanity number.
    double fopt = 0;
    if (sm.has("FOPR")) {
      const std::vector<double> q = sm.get("FOPR");
      for (size_t k = 1; k < time.size() && k < q.size(); ++k)
        fopt += 0.5 * (q[k] + q[k - 1]) * (time[k] - time[k - 1]);
    }
    std::printf(
        "\nOPM Flow SPE9 (9000 cells, %zu summary steps to %.0f %s): %.2f s wall "
        "(flow process %.2f s), integrated FOPR %.4g %s x %s  [load %s]\n",
        time.size(), time.empty() ? 0.0 : time.back(), sm.unit("TIME").c_str(), t, run.seconds,
        fopt, sm.has("FOPR") ? sm.unit("FOPR").c_str() : "-", sm.unit("TIME").c_str(),
        load().c_str());
    fs::remove_all(dir);
  }
}
