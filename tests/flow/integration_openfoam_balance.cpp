// fracpipeDarcyFoam's per-step mass balance on a mapper-like case (issue: 0.6-25 % balance
// errors on the quickstart mapper case). The mapper writes fracture cells of k ~ 1e-9 m^2
// in a 100 nD (1e-19 m^2) matrix: face transmissibilities ~1e11 times a cell's storage
// term, pressures ~4e7 Pa. OpenFOAM's residual (diag p_i - sum T p_j) then has a round-off
// far above the step's flow, and the plain solve's balance stalls (~1e-5 on the quickstart
// case at any tolerance). The solver corrects each step against the residual in flux form
// (system/fvSolution massBalance); this test runs the real solver at the default options
// and checks balance.csv every step: a BHP producer and, separately, a two-layer producer
// under rate control (its flowing pressure is an unknown of the corrections too). Without
// the corrections (max_balance_corrections = 0) the same case is far outside the bar, so
// the case does exercise them.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "flow/builtin.hpp"
#include "flow/grid.hpp"
#include "flow/openfoam.hpp"

namespace fs = std::filesystem;
namespace foam = flow::openfoam;

namespace {

// The solver's default bound (Options::balance_tolerance, 1e-7 of the step's flow), 1% for the
// round-off of recomputing it from the written accumulation and well volume.
const double kBalance = 1.01 * foam::Options{}.balance_tolerance;
// Without corrections the case must be well outside the bar (measured ~1e-5 .. 1e-4).
constexpr double kUncorrectedAbove = 1e-7;

constexpr int kN = 40;           // 40 x 40 x 2 cells of 0.25 m (mapper quickstart: 64 x 64 x 4)
constexpr double kH = 0.25;      // m
constexpr double kP0 = 3.79e7;   // Pa (5500 psi)
constexpr double kBhp = 6.89e6;  // Pa (1000 psi)
constexpr double kDt = 30 * 86400.0;
constexpr int kSteps = 6;

std::string temp_dir(const std::string& tag) {
  std::string pattern = (fs::temp_directory_path() / ("fracpipe-foam-" + tag + "-XXXXXX")).string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

bool have_solver() {
  return !foam::solver_path().empty() && fs::exists(foam::solver_path());
}

#define REQUIRE_SOLVER()                                                                 \
  if (!have_solver())                                                                    \
  GTEST_SKIP() << "fracpipeDarcyFoam not built: run flow/openfoam/fetch_headers.sh and " \
                  "reconfigure"

// Matrix 100 nD (kz 0.1 of it), porosity 0.1, as cases/mapper/quickstart_map.yaml; two
// fracture traces through the well cell like the zigzag mapper's: one along x (k 8.7e-9 m^2,
// the quickstart's largest) and a stepped diagonal one (2.4e-9 m^2), porosity 0.3, over both
// layers.
flow::Grid mapper_like_grid() {
  flow::Grid g = flow::Grid::uniform(kN, kN, 2, kH, kH, kH, 1e-19, 0.1);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const int c = g.index(i, j, k);
        g.kz[c] = 1e-20;
        double kf = 0;
        if (j == kN / 2 && i >= 6 && i <= 33) kf = 8.7e-9;
        if ((i == j || i == j + 1) && i >= 8 && i <= 30) kf = std::max(kf, 2.4e-9);
        if (kf > 0) {
          g.kx[c] = g.ky[c] = kf;
          g.kz[c] = 0.5 * kf;
          g.porosity[c] = 0.3;
        }
      }
  return g;
}

foam::Case mapper_like_case(flow::WellControl control, double target) {
  foam::Case c;
  c.grid = mapper_like_grid();
  c.fluid.viscosity = 1e-3;
  c.fluid.total_compressibility = 1e-9;
  c.fluid.reference_pressure = kP0;
  flow::Well w;
  w.name = "PROD";
  w.completions = {{kN / 2, kN / 2, 0, 0.0}, {kN / 2, kN / 2, 1, 0.0}};
  w.radius = 0.02;
  w.control = control;
  w.target = target;
  c.wells = {w};
  c.dt = kDt;
  c.steps = kSteps;
  return c;
}

void expect_balanced(const flow::Series& s, const std::string& what) {
  ASSERT_EQ(s.mass_balance_error.size(), static_cast<std::size_t>(kSteps)) << what;
  for (std::size_t n = 0; n < s.mass_balance_error.size(); ++n)
    EXPECT_LE(s.mass_balance_error[n], kBalance) << what << ": step " << n + 1;
  std::printf("%s: largest balance error %.3g\n", what.c_str(),
              *std::max_element(s.mass_balance_error.begin(), s.mass_balance_error.end()));
  // The well does produce (the balance is of a real flow, not of nothing).
  for (double q : s.rate.at(0)) EXPECT_LT(q, -1e-10) << what;
}

}  // namespace

TEST(OpenFoamBalance, BhpProducerInFracturedTightMatrix) {
  REQUIRE_SOLVER();
  const std::string dir = temp_dir("balance-bhp");
  const foam::Case c = mapper_like_case(flow::WellControl::kBhp, kBhp);
  expect_balanced(foam::run_case(dir, c), "bhp, default options");

  foam::Options plain;
  plain.max_balance_corrections = 0;
  const flow::Series s = foam::run_case(dir, c, plain);
  const double worst = *std::max_element(s.mass_balance_error.begin(), s.mass_balance_error.end());
  EXPECT_GT(worst, kUncorrectedAbove) << "the case no longer needs the corrections";
  std::printf("bhp, no corrections: largest balance error %.3g\n", worst);
  fs::remove_all(dir);
}

TEST(OpenFoamBalance, MultiCellRateProducerInFracturedTightMatrix) {
  REQUIRE_SOLVER();
  const std::string dir = temp_dir("balance-rate");
  // About the BHP producer's late rate, so p_w stays positive over the six steps.
  const foam::Case c = mapper_like_case(flow::WellControl::kRate, -2e-9);
  const flow::Series s = foam::run_case(dir, c);
  expect_balanced(s, "rate, default options");
  // The rate constraint's residual is part of the corrected imbalance, so the rate holds
  // to the same bound (measured 6.6e-7: with no BHP well there is no shift, and the well
  // cells' absolute pressures are within ~1e-4 Pa of p_w).
  for (double q : s.rate.at(0)) EXPECT_NEAR(q, -2e-9, 2e-9 * kBalance);
  fs::remove_all(dir);
}
