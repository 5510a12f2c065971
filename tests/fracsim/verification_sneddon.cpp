// Sneddon crack: opening of a pressurised straight crack against the exact plane-strain
// solution, with E' measured on the packing (issue 2).
#include <gtest/gtest.h>

#include <cmath>

#include "fracsim/run.hpp"
#include "support/tolerances.hpp"

using namespace fracsim;

namespace {
// max_ratio: amplitude w0 of the least-squares fit w(s) = w0 sqrt(1 - s^2/a^2) over all
// cut bonds, against 4 p a / E'. A single cut is a poor estimate of the maximum: a bond
// crossing the crack at a shallow angle, or a loosely bonded face particle, can sit 10-15%
// off the profile (measured), while the fitted amplitude averages the ~70 cuts.
struct Fit {
  double max_ratio, l2, raw_max_ratio;
};
Fit compare(const RunResult& r) {
  const CrackResult& cr = r.cracks.at(0);
  const double Ep = r.calibration.measured.plane_strain_modulus;
  const double a = cr.crack.half_length, p = cr.crack.pressure;
  double num = 0, den = 0, wmax = 0, fw = 0, ff = 0;
  for (std::size_t k = 0; k < cr.cuts.size(); ++k) {
    const double s = cr.cuts[k].s;
    const double shape = std::sqrt(std::max(0.0, 1 - s * s / (a * a)));
    const double exact = 4 * p * a / Ep * shape;
    num += (cr.opening[k] - exact) * (cr.opening[k] - exact);
    den += exact * exact;
    wmax = std::max(wmax, cr.opening[k]);
    fw += shape * cr.opening[k];
    ff += shape * shape;
  }
  return {(fw / ff) / (4 * p * a / Ep), std::sqrt(num / den), wmax / (4 * p * a / Ep)};
}
}  // namespace

class Sneddon : public ::testing::TestWithParam<int> {};

TEST_P(Sneddon, OpeningMatchesExactSolution) {
  Scene s = load_scene(FRACPIPE_SOURCE_DIR "/cases/verification/sneddon.yaml");
  s.seed = GetParam();
  s.packing.seed = static_cast<std::uint64_t>(GetParam());
  const double d_mean = s.packing.r_min + s.packing.r_max;
  ASSERT_GE(s.cracks.at(0).half_length, 20 * d_mean);
  RunOptions opt;
  opt.cache_dir = "-";
  const RunResult r = simulate(s, opt);
  ASSERT_GT(r.cracks[0].cuts.size(), 30u);
  const Fit f = compare(r);
  RecordProperty("max_opening_ratio", std::to_string(f.max_ratio));
  RecordProperty("profile_l2", std::to_string(f.l2));
  std::printf(
      "Sneddon: %zu particles, %zu cut bonds, fitted w_max / (4 p a / E') = %.4f, "
      "largest single cut %.4f, profile L2 = %.4f\n",
      r.packing.size(), r.cracks[0].cuts.size(), f.max_ratio, f.raw_max_ratio, f.l2);
  EXPECT_NEAR(f.max_ratio, 1.0, fracpipe::tol::kSneddonMax);
  EXPECT_LT(f.l2, fracpipe::tol::kSneddonProfile);
  EXPECT_LT(r.final_residual, 1e-10);
  EXPECT_EQ(r.events.size(), 0u);  // unbreakable bonds: pure elasticity
}
// Two packings: the lattice is random, the verdict must not hang on one realisation.
INSTANTIATE_TEST_SUITE_P(Seeds, Sneddon, ::testing::Values(3, 4));

// The same Sneddon scene with the seed's relaxation solver: both solvers reach the same
// displacements at the same (tight) residual.
TEST(SneddonSolvers, RelaxationAgreesWithDirect) {
  Scene s = load_scene(FRACPIPE_SOURCE_DIR "/cases/verification/sneddon.yaml");
  RunOptions opt;
  opt.cache_dir = "-";
  const RunResult direct = simulate(s, opt);
  s.solver = "relaxation";
  s.relaxation.tolerance = 1e-11;
  const RunResult relax = simulate(s, opt);
  const double diff = (direct.u - relax.u).norm() / direct.u.norm();
  std::printf(
      "Sneddon, %zu particles: direct residual %.2e, relaxation residual %.2e, "
      "relative displacement difference %.2e\n",
      direct.packing.size(), direct.final_residual, relax.final_residual, diff);
  EXPECT_LT(relax.final_residual, 1e-10);
  EXPECT_LT(diff, fracpipe::tol::kSolverAgreement);
}
