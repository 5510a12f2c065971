// fracpipeDarcyFoam through the runner (issue 4): a heterogeneous 20 x 20 x 1 grid with an
// injector under rate control and a producer under BHP control. The written case passes
// OpenFOAM's checkMesh; the mass balances; 10 + 10 steps from a time folder equal 20
// steps; pressures and well rates and pressures equal the built-in solver's.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "common/fs.hpp"
#include "flow/builtin.hpp"
#include "flow/grid.hpp"
#include "flow/openfoam.hpp"

namespace fs = std::filesystem;
namespace foam = flow::openfoam;

namespace {

// OpenFOAM solves to a normalised residual of 1e-10 (GAMG); the built-in solver is direct
// with iterative refinement. Both discretise identically, so they differ by the iterative
// solver's error only: measured ~1e-9 relative on pressure changes; 1e-6 is the bar.
constexpr double kAgreement = 1e-6;
// A restart reads p written with 17 digits, so it continues bit-for-bit up to the solver's
// initial guess, which is the same field: the issue asks for ~1e-9.
constexpr double kRestart = 1e-9;
// Per-step mass balance of an iterative solve at tolerance 1e-10 (DESIGN 8).
constexpr double kMassBalance = 1e-6;

constexpr double kP0 = 2.0e7;     // Pa
constexpr double kDt = 3600.0;    // s
constexpr double kRate = 2.0e-4;  // m^3/s injected
constexpr double kBhp = 1.8e7;    // Pa, producer

std::string temp_dir(const std::string& tag) {
  std::string pattern = (fs::temp_directory_path() / ("fracpipe-foam-" + tag + "-XXXXXX")).string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

flow::Grid heterogeneous_grid() {
  flow::Grid g = flow::Grid::uniform(20, 20, 1, 10.0, 10.0, 5.0, 1e-13, 0.2);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i) {
      const int c = g.index(i, j, 0);
      // Smooth variation over two decades plus a high-permeability streak (a fracture).
      const double s = std::sin(0.7 * i) * std::cos(0.45 * j);
      g.kx[c] = 1e-13 * std::pow(10.0, s);
      g.ky[c] = 0.5 * g.kx[c];
      g.kz[c] = 0.1 * g.kx[c];
      g.porosity[c] = 0.15 + 0.05 * std::cos(0.3 * i + 0.2 * j);
      if (j == 10 && i >= 4 && i <= 15) g.kx[c] = g.ky[c] = 1e-11;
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

std::vector<flow::Well> wells() {
  flow::Well inj;
  inj.name = "INJ";
  inj.completions = {{3, 4, 0, 0.0}};
  inj.control = flow::WellControl::kRate;
  inj.target = kRate;
  flow::Well prod;
  prod.name = "PROD";
  prod.completions = {{16, 15, 0, 0.0}};
  prod.control = flow::WellControl::kBhp;
  prod.target = kBhp;
  return {inj, prod};
}

foam::Case make_case(int steps) {
  foam::Case c;
  c.grid = heterogeneous_grid();
  c.fluid = fluid();
  c.wells = wells();
  c.dt = kDt;
  c.steps = steps;
  return c;
}

double rel(double a, double b, double scale) {
  return std::abs(a - b) / scale;
}

bool have_solver() {
  return !foam::solver_path().empty() && fs::exists(foam::solver_path());
}

#define REQUIRE_SOLVER()                                                                 \
  if (!have_solver())                                                                    \
  GTEST_SKIP() << "fracpipeDarcyFoam not built: run flow/openfoam/fetch_headers.sh and " \
                  "reconfigure"

}  // namespace

TEST(OpenFoam, WrittenCasePassesCheckMesh) {
  const std::string dir = temp_dir("mesh");
  foam::write_case(dir, make_case(1));
  EXPECT_NO_THROW(foam::check_mesh(dir));
  const std::string log = common::read_file(dir + "/log.checkMesh");
  EXPECT_NE(log.find("cells:            400"), std::string::npos) << log;
  EXPECT_NE(log.find("Mesh OK."), std::string::npos) << log;
  fs::remove_all(dir);
}

TEST(OpenFoam, MatchesBuiltinAndBalancesMass) {
  REQUIRE_SOLVER();
  const std::string dir = temp_dir("compare");
  const foam::Case c = make_case(20);
  const flow::Series of = foam::run_case(dir, c);

  flow::BuiltinModel builtin(c.grid, c.fluid, c.wells);
  builtin.set_uniform_pressure(kP0);
  const flow::Series bi = builtin.run(std::vector<double>(20, kDt));

  ASSERT_EQ(of.time.size(), 20u);
  ASSERT_EQ(of.pressure.size(), 20u);
  ASSERT_EQ(of.well_names, (std::vector<std::string>{"INJ", "PROD"}));
  double worst_p = 0, worst_rate = 0, worst_bhp = 0;
  for (int s = 0; s < 20; ++s) {
    EXPECT_NEAR(of.time[s], (s + 1) * kDt, 1e-6 * kDt);
    // Pressures relative to the drawdown scale (|p - p0| ~ 1e6 Pa), not to p ~ 2e7.
    for (std::size_t cell = 0; cell < of.pressure[s].size(); ++cell)
      worst_p = std::max(worst_p, rel(of.pressure[s][cell], bi.pressure[s][cell], kP0 - kBhp));
    for (int w = 0; w < 2; ++w) {
      worst_rate = std::max(worst_rate, rel(of.rate[w][s], bi.rate[w][s], std::abs(bi.rate[w][s])));
      worst_bhp = std::max(worst_bhp, rel(of.bhp[w][s], bi.bhp[w][s], kP0 - kBhp));
    }
  }
  std::printf("OpenFOAM vs built-in, max relative difference: pressure %.3g, rate %.3g, bhp %.3g\n",
              worst_p, worst_rate, worst_bhp);
  EXPECT_LT(worst_p, kAgreement);
  EXPECT_LT(worst_rate, kAgreement);
  EXPECT_LT(worst_bhp, kAgreement);
  EXPECT_DOUBLE_EQ(of.rate[0][0], kRate);
  EXPECT_LT(of.rate[1][19], 0.0);  // the producer produces

  // Mass balance, per step as the solver reports it and over the run from the fields.
  for (double e : of.mass_balance_error) EXPECT_LT(e, kMassBalance);
  const auto phi = foam::read_scalar_field(dir, "0", "porosity");
  const double vol = c.grid.cell_volume();
  double accumulation = 0, injected = 0;
  for (std::size_t cell = 0; cell < phi.size(); ++cell)
    accumulation += vol * phi[cell] * c.fluid.total_compressibility * (of.pressure[19][cell] - kP0);
  for (int s = 0; s < 20; ++s) injected += kDt * (of.rate[0][s] + of.rate[1][s]);
  EXPECT_LT(std::abs(accumulation - injected) / std::abs(kDt * 20 * kRate), kMassBalance)
      << "accumulation " << accumulation << " m^3, injected " << injected << " m^3";
  fs::remove_all(dir);
}

TEST(OpenFoam, RestartTenPlusTenEqualsTwenty) {
  REQUIRE_SOLVER();
  const std::string a = temp_dir("twenty"), b = temp_dir("restart");
  const flow::Series full = foam::run_case(a, make_case(20));
  foam::run_case(b, make_case(10));
  foam::extend(b, 10);
  foam::run(b);
  const flow::Series restarted = foam::read_results(b);
  ASSERT_EQ(restarted.time.size(), 20u);
  ASSERT_EQ(restarted.pressure.size(), 20u);
  double worst = 0;
  for (std::size_t cell = 0; cell < full.pressure[19].size(); ++cell)
    worst = std::max(worst, rel(restarted.pressure[19][cell], full.pressure[19][cell], kP0 - kBhp));
  for (int s = 0; s < 20; ++s)
    for (int w = 0; w < 2; ++w) {
      worst = std::max(worst, rel(restarted.rate[w][s], full.rate[w][s], kRate));
      worst = std::max(worst, rel(restarted.bhp[w][s], full.bhp[w][s], kP0 - kBhp));
    }
  std::printf("restart 10 + 10 vs 20 steps, max relative difference %.3g\n", worst);
  EXPECT_LT(worst, kRestart);
  EXPECT_TRUE(fs::exists(b + "/log.fracpipeDarcyFoam.1"));  // the second run's own log
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(OpenFoam, RestartPicksUpEditedPressureAndPermeability) {
  REQUIRE_SOLVER();
  const std::string dir = temp_dir("edit");
  foam::run_case(dir, make_case(10));
  const std::string t = foam::time_folders(dir).back();
  // The EnKF's update: new pressures and permeabilities in the last time folder.
  auto p = foam::read_scalar_field(dir, t, "p");
  for (double& x : p) x += 1e5;
  foam::write_pressure(dir, t, p);
  flow::Grid g = heterogeneous_grid();
  for (double& k : g.kx) k *= 2;
  foam::write_permeability(dir, t, g.kx, g.ky, g.kz);
  foam::extend(dir, 10);
  foam::run(dir);
  const flow::Series of = foam::read_results(dir);

  flow::BuiltinModel builtin(g, fluid(), wells());
  flow::State st;
  st.time = 10 * kDt;
  st.pressure = p;
  builtin.set_state(st);
  const flow::Series bi = builtin.run(std::vector<double>(10, kDt));
  double worst = 0;
  for (std::size_t cell = 0; cell < p.size(); ++cell)
    worst = std::max(worst, rel(of.pressure[19][cell], bi.pressure[9][cell], kP0 - kBhp));
  for (int w = 0; w < 2; ++w) worst = std::max(worst, rel(of.rate[w][19], bi.rate[w][9], kRate));
  EXPECT_LT(worst, kAgreement);
  fs::remove_all(dir);
}

TEST(OpenFoam, SolverFailureNamesTheLog) {
  REQUIRE_SOLVER();
  const std::string dir = temp_dir("fail");
  foam::write_case(dir, make_case(2));
  {
    std::ofstream wells(dir + "/constant/wells");
    wells << "FoamFile { version 2.0; format ascii; class dictionary; object wells; }\n"
             "wells { BAD { mode sideways; value 1; cells (0); WI (1e-12); } }\n";
  }
  try {
    foam::run(dir);
    FAIL() << "a bad wells file must fail";
  } catch (const common::RunError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(dir + "/log.fracpipeDarcyFoam"), std::string::npos) << what;
    EXPECT_NE(common::read_file(dir + "/log.fracpipeDarcyFoam").find("sideways"),
              std::string::npos);
  }
  fs::remove_all(dir);
}

TEST(OpenFoam, MissingProgramIsARunError) {
  const std::string dir = temp_dir("missing");
  EXPECT_THROW(foam::run_utility(dir, {"fracpipe-no-such-openfoam-tool"}), common::RunError);
  fs::remove_all(dir);
}

TEST(OpenFoam, MultiCellRateWellMatchesBuiltin) {
  REQUIRE_SOLVER();
  // A rate well completed in two cells of different permeability: its flowing pressure is
  // solved for (superposition in the solver, an extra unknown in the built-in model).
  const std::string dir = temp_dir("multi");
  foam::Case c = make_case(5);
  c.wells[0].completions = {{3, 4, 0, 0.0}, {4, 5, 0, 0.0}};
  const flow::Series of = foam::run_case(dir, c);
  flow::BuiltinModel builtin(c.grid, c.fluid, c.wells);
  builtin.set_uniform_pressure(kP0);
  const flow::Series bi = builtin.run(std::vector<double>(5, kDt));
  double worst = 0;
  for (int s = 0; s < 5; ++s) {
    for (std::size_t cell = 0; cell < of.pressure[s].size(); ++cell)
      worst = std::max(worst, rel(of.pressure[s][cell], bi.pressure[s][cell], kP0 - kBhp));
    for (int w = 0; w < 2; ++w) {
      worst = std::max(worst, rel(of.rate[w][s], bi.rate[w][s], kRate));
      worst = std::max(worst, rel(of.bhp[w][s], bi.bhp[w][s], kP0 - kBhp));
    }
    EXPECT_NEAR(of.rate[0][s], kRate, 1e-9 * kRate);
  }
  EXPECT_LT(worst, kAgreement);
  fs::remove_all(dir);
}
