// The fixed-point accelerators of the flow-mechanics coupling on a linear map whose plain
// iteration diverges (as the coupled step does once a crack opens: the fracture volume
// answers a pressure change more strongly than the fluid's compressibility).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "fracsim/coupling.hpp"

using fracsim::CouplingAcceleration;
using fracsim::FixedPointAccelerator;

namespace {

// F(x) = A x + b, A symmetric with eigenvalues spread over [-6, 0.9] (a random
// orthogonal basis from a fixed Householder sequence): the fixed point is
// x* = (I - A)^-1 b, and x <- x + w (F(x) - x) diverges for w = 0.5 (factor 1 + w (l - 1)
// = -2.5 at l = -6).
struct LinearMap {
  int n = 12;
  Eigen::MatrixXd A;
  Eigen::VectorXd b, xstar;
  LinearMap() {
    Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(n, n);
    for (int k = 0; k < n; ++k) {
      Eigen::VectorXd v(n);
      for (int i = 0; i < n; ++i) v[i] = std::sin(1.3 * (i + 1) * (k + 2)) + 0.1 * i;
      v.normalize();
      Q = (Eigen::MatrixXd::Identity(n, n) - 2 * v * v.transpose()) * Q;
    }
    Eigen::VectorXd lambda(n);
    for (int i = 0; i < n; ++i) lambda[i] = -6.0 + 6.9 * i / (n - 1);
    A = Q * lambda.asDiagonal() * Q.transpose();
    b = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
    xstar = (Eigen::MatrixXd::Identity(n, n) - A).lu().solve(b);
  }
  std::vector<double> apply(const std::vector<double>& x) const {
    const Eigen::VectorXd y = A * Eigen::Map<const Eigen::VectorXd>(x.data(), n) + b;
    return {y.data(), y.data() + n};
  }
  // Iterations until |F(x) - x| <= 1e-10 |F(x)| (the coupling's own test), or -1.
  int iterate(FixedPointAccelerator& acc, int limit, double* error = nullptr) const {
    std::vector<double> x(n, 0.0);
    for (int it = 1; it <= limit; ++it) {
      const std::vector<double> fx = apply(x);
      double num = 0, den = 0;
      for (int i = 0; i < n; ++i) {
        num += (fx[i] - x[i]) * (fx[i] - x[i]);
        den += fx[i] * fx[i];
      }
      if (!std::isfinite(num)) return -1;
      if (std::sqrt(num / den) <= 1e-10) {
        if (error)
          *error = (Eigen::Map<const Eigen::VectorXd>(x.data(), n) - xstar).norm() / xstar.norm();
        return it;
      }
      acc.next(x, fx);
    }
    return -1;
  }
};

}  // namespace

TEST(Coupling, QuasiNewtonConvergesWherePlainIterationDiverges) {
  const LinearMap map;
  FixedPointAccelerator none(CouplingAcceleration::kNone, 0.5);
  EXPECT_EQ(map.iterate(none, 200), -1);
  // IQN-ILS is exact on a linear map after n + 1 independent differences (the secant
  // conditions pin the inverse Jacobian): expect convergence within n + 3 iterations.
  FixedPointAccelerator iqn(CouplingAcceleration::kIqnIls, 0.5);
  double error = 1;
  const int its = map.iterate(iqn, 200, &error);
  ASSERT_GT(its, 0);
  EXPECT_LE(its, map.n + 3);
  EXPECT_LT(error, 1e-8);
  EXPECT_GT(iqn.columns(), 0);
  EXPECT_EQ(iqn.fallbacks(), 0);
  // Aitken's scalar factor can only damp every mode alike; it converges here, slower.
  FixedPointAccelerator aitken(CouplingAcceleration::kAitken, 0.5);
  const int its_aitken = map.iterate(aitken, 2000);
  ASSERT_GT(its_aitken, 0);
  EXPECT_GT(its_aitken, its);
}

TEST(Coupling, ResetForgetsTheHistory) {
  const LinearMap map;
  FixedPointAccelerator iqn(CouplingAcceleration::kIqnIls, 0.5);
  const int first = map.iterate(iqn, 200);
  iqn.reset();
  EXPECT_EQ(iqn.columns(), 0);
  const int second = map.iterate(iqn, 200);
  EXPECT_EQ(first, second);  // the same sequence again, not a warm start
}

TEST(Coupling, NamesParse) {
  EXPECT_EQ(fracsim::parse_coupling_acceleration("iqn-ils"), CouplingAcceleration::kIqnIls);
  EXPECT_EQ(fracsim::parse_coupling_acceleration("aitken"), CouplingAcceleration::kAitken);
  EXPECT_EQ(fracsim::parse_coupling_acceleration("none"), CouplingAcceleration::kNone);
  EXPECT_THROW(fracsim::parse_coupling_acceleration("newton"), std::invalid_argument);
}

// The stall test that stops a round of coupling iterations early (coupled.cpp): a plateau
// stalls, steady convergence (halving at least every 8 iterations) and a round shorter than
// 15 iterations do not.
TEST(Coupling, StallMeansNoHalvingOverTheWindow) {
  std::vector<double> plateau = {0.3, 0.8, 0.5};
  for (int k = 0; k < 12; ++k) plateau.push_back(0.1 + 0.001 * (k % 3));
  EXPECT_EQ(plateau.size(), 15u);
  EXPECT_TRUE(fracsim::coupling_stalled(plateau));
  plateau.pop_back();
  EXPECT_FALSE(fracsim::coupling_stalled(plateau)) << "14 iterations: too early to tell";

  std::vector<double> slow;  // halves every 7 iterations: slow, but converging
  for (int k = 0; k < 30; ++k) slow.push_back(std::pow(0.5, k / 7.0));
  for (std::size_t n = 1; n <= slow.size(); ++n)
    EXPECT_FALSE(fracsim::coupling_stalled({slow.begin(), slow.begin() + n})) << n;

  // A spike after progress is judged against the best before the window.
  std::vector<double> spike = {1, 0.1, 0.01};
  for (int k = 0; k < 12; ++k) spike.push_back(0.5);
  EXPECT_TRUE(fracsim::coupling_stalled(spike));
}

// flow.coupling.restart_stagnant: a quasi-Newton step after which the residual is the same
// drops the history and takes the relaxed step; on the linear map (whose quasi-Newton
// residual grows at times while it converges) it never triggers.
TEST(Coupling, StagnantQuasiNewtonStepRestarts) {
  const LinearMap map;
  FixedPointAccelerator plain(CouplingAcceleration::kIqnIls, 0.5);
  FixedPointAccelerator restarting(CouplingAcceleration::kIqnIls, 0.5, 30, true);
  EXPECT_EQ(map.iterate(plain, 200), map.iterate(restarting, 200));
  EXPECT_EQ(restarting.restarts(), 0);

  FixedPointAccelerator acc(CouplingAcceleration::kIqnIls, 0.5, 30, true);
  std::vector<double> x{0.0, 0.0};
  acc.next(x, {1.0, 2.0});  // relaxed: x = (0.5, 1)
  std::vector<double> fx{x[0] + 0.5, x[1] + 1.5};
  acc.next(x, fx);  // a quasi-Newton step from one column
  ASSERT_EQ(acc.columns(), 1);
  const std::vector<double> before = x;
  acc.next(x, {x[0] + 0.5, x[1] + 1.5});  // the same residual after it: stagnant
  EXPECT_EQ(acc.restarts(), 1);
  EXPECT_EQ(acc.columns(), 0);
  EXPECT_DOUBLE_EQ(x[0], before[0] + 0.25);
  EXPECT_DOUBLE_EQ(x[1], before[1] + 0.75);
}
