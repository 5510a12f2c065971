// Elastic calibration (issue 2): after calibrating the beam modulus with a biaxial test
// along x, an independent biaxial test along y measures E' within 3% of the target, for
// three seeds; the same packing parameters give the same numbers twice. Patch test:
// uniform wall strain gives a uniform mean stress in the interior.
#include <gtest/gtest.h>

#include <cmath>

#include "fracsim/calibration.hpp"
#include "support/tolerances.hpp"

using namespace fracsim;

namespace {
PackingParams params(std::uint64_t seed, double side) {
  PackingParams pp;
  pp.box = Box{0, 0, side, side};
  pp.r_min = 0.4;
  pp.r_max = 0.6;
  pp.seed = seed;
  return pp;
}
constexpr double kE = 40e9, kNu = 0.2;
const double kTargetEp = kE / (1 - kNu * kNu);
}  // namespace

class Calibration3Seeds : public ::testing::TestWithParam<int> {};

TEST_P(Calibration3Seeds, IndependentTestMeasuresTargetModulus) {
  const Packing p = generate_packing(params(GetParam(), 60));
  const Calibration c = calibrate(p, MechParams{}, kTargetEp, kNu, true);
  const BiaxialResult y = biaxial_test(p, c.params, 1e-4, 0.6, /*axis=*/1);
  std::printf(
      "seed %d: %zu particles, x-test E' %.4g, y-test E' %.4g (target %.4g), "
      "nu %.3f / %.3f, shear ratio %.3g, %d tests\n",
      GetParam(), p.size(), c.measured.plane_strain_modulus, y.plane_strain_modulus, kTargetEp,
      c.measured.poisson_ratio, y.poisson_ratio, c.params.shear_ratio, c.tests);
  EXPECT_NEAR(c.measured.plane_strain_modulus / kTargetEp, 1.0, 1e-9);  // exact by linearity
  EXPECT_NEAR(y.plane_strain_modulus / kTargetEp, 1.0, fracpipe::tol::kModulus);
  EXPECT_LT(y.residual, 1e-10);
}
INSTANTIATE_TEST_SUITE_P(Seeds, Calibration3Seeds, ::testing::Values(1, 2, 3));

TEST(Calibration, SameParametersSameNumbers) {
  const Packing a = generate_packing(params(9, 40)), b = generate_packing(params(9, 40));
  const Calibration ca = calibrate(a, MechParams{}, kTargetEp, kNu, true);
  const Calibration cb = calibrate(b, MechParams{}, kTargetEp, kNu, true);
  EXPECT_EQ(ca.params.beam_E, cb.params.beam_E);
  EXPECT_EQ(ca.params.shear_ratio, cb.params.shear_ratio);
  EXPECT_EQ(ca.measured.poisson_ratio, cb.measured.poisson_ratio);
  EXPECT_EQ(ca.measured.plane_strain_modulus, cb.measured.plane_strain_modulus);
}

TEST(PatchTest, UniformWallStrainGivesUniformInteriorMeanStress) {
  const Packing p = generate_packing(params(4, 80));
  MechParams mp;
  mp.beam_E = 3e10;
  Model m(p, mp);
  const Box b = m.container();
  const double e = 1e-4;
  m.walls.displacement = {e * b.width / 2, e * b.width / 2, e * b.height / 2, e * b.height / 2};
  Eigen::VectorXd u;
  make_direct_solver()->solve(m, u);
  const auto f = wall_forces(m, u);
  const double mean_wall =
      -0.5 * (0.5 * (f[kLeft] + f[kRight]) / b.height + 0.5 * (f[kBottom] + f[kTop]) / b.width);
  // Homogenised stress of 3 x 3 windows tiling the central 60% (Love-Weber: sigma =
  // (1/A) sum over bonds with midpoint inside of f_on_i (x) (x_j - x_i)).
  const int nw = 3;
  const double x0 = b.x0 + 0.2 * b.width, y0 = b.y0 + 0.2 * b.height;
  const double wx = 0.6 * b.width / nw, wy = 0.6 * b.height / nw;
  std::vector<double> sxx(nw * nw, 0), syy(nw * nw, 0);
  for (int k = 0; k < m.bonds(); ++k) {
    const Bond& bd = p.bonds[k];
    const double mx = 0.5 * (p.x[bd.i] + p.x[bd.j]), my = 0.5 * (p.y[bd.i] + p.y[bd.j]);
    const int ix = static_cast<int>(std::floor((mx - x0) / wx));
    const int iy = static_cast<int>(std::floor((my - y0) / wy));
    if (ix < 0 || iy < 0 || ix >= nw || iy >= nw) continue;
    const BeamForces bf = beam_forces(m.nx(k), m.ny(k), m.section(k), m.bond_dofs(k, u));
    const double lx = p.x[bd.j] - p.x[bd.i], ly = p.y[bd.j] - p.y[bd.i];
    sxx[iy * nw + ix] += -bf.dof[0] * lx / (wx * wy);
    syy[iy * nw + ix] += -bf.dof[1] * ly / (wx * wy);
  }
  for (int w = 0; w < nw * nw; ++w) {
    const double mean = 0.5 * (sxx[w] + syy[w]);
    std::printf("window %d: mean stress %.4g Pa (walls %.4g Pa), ratio %.4f\n", w, mean, mean_wall,
                mean / mean_wall);
    EXPECT_NEAR(mean / mean_wall, 1.0, fracpipe::tol::kPatch) << "window " << w;
  }
  // The per-particle mean stress written to result.h5 (particle_mean_stress): its
  // area-weighted average over the particles in the central 60% is the same homogenised
  // stress, within the same tolerance.
  const std::vector<double> ps = particle_mean_stress(m, u);
  double sum = 0, area = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.x[i] < x0 || p.x[i] > x0 + 0.6 * b.width || p.y[i] < y0 || p.y[i] > y0 + 0.6 * b.height)
      continue;
    const double a = p.r[i] * p.r[i];
    sum += ps[i] * a;
    area += a;
  }
  std::printf("particles: area-weighted mean stress %.4g Pa, ratio %.4f\n", sum / area,
              sum / area / mean_wall);
  EXPECT_NEAR(sum / area / mean_wall, 1.0, fracpipe::tol::kPatch);
}
