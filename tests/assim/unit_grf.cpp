// Random fields, streams, cell lists and the covariance-method trend.
#include <gtest/gtest.h>

#include <cmath>

#include "assim/grf.hpp"
#include "assim/model_error.hpp"
#include "support/tolerances.hpp"

TEST(Grf, FactorReproducesGaussianVariogramCovariance) {
  const Eigen::MatrixXd C = assim::gaussian_covariance(6, 5, 20.0, 20.0, 0.2, 100.0);
  EXPECT_NEAR(C(0, 0), 0.04, 1e-15);
  EXPECT_NEAR(C(0, 1), 0.04 * std::exp(-3.0 * 400 / 1e4), 1e-15);  // seed eq. 7.12
  const assim::GaussianField f(C);
  EXPECT_LT((f.factor() * f.factor().transpose() - C).cwiseAbs().maxCoeff(),
            fracpipe::tol::kRoundOff);
}

TEST(Grf, SampleCovarianceWithinMonteCarloError) {
  const int N = 4000;
  const assim::GaussianField f(5, 4, 1.0, 1.0, 1.5, 3.0);
  const Eigen::MatrixXd C = assim::gaussian_covariance(5, 4, 1.0, 1.0, 1.5, 3.0);
  assim::Rng rng({3});
  const Eigen::MatrixXd X = f.sample(rng, N);
  const Eigen::MatrixXd A = X.colwise() - X.rowwise().mean();
  const Eigen::MatrixXd S = A * A.transpose() / (N - 1.0);
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j)  // 4 standard errors of a sample covariance
      EXPECT_NEAR(S(i, j), C(i, j), 4 * std::sqrt((C(i, j) * C(i, j) + C(i, i) * C(j, j)) / N));
}

TEST(Grf, StreamsAreReproducibleAndIndependentOfOrder) {
  assim::Rng a({7, 2, 5}), b({7, 2, 5}), c({7, 2, 6});
  const double x = a.normal();
  EXPECT_EQ(x, b.normal());
  EXPECT_NE(x, c.normal());
  EXPECT_THROW(assim::GaussianField(-Eigen::MatrixXd::Identity(3, 3)), std::invalid_argument);
}

TEST(Grf, ParseCellsAndTrend) {
  const auto cells = assim::parse_cells("10:18, 5; (2,2)", 20, 20);
  ASSERT_EQ(cells.size(), 10u);
  EXPECT_EQ(cells[0], 9 + 20 * 4);
  EXPECT_EQ(cells[9], 1 + 20 * 1);
  EXPECT_THROW(assim::parse_cells("10:21,5", 20, 20), std::invalid_argument);
  EXPECT_THROW(assim::parse_cells("10-12,5", 20, 20), std::invalid_argument);
  EXPECT_THROW(assim::parse_cells("10", 20, 20), std::invalid_argument);
  assim::CovarianceMethod m;
  m.c1 = 1;
  m.c2 = 0.5;
  m.tau1 = m.tau2 = 20;
  m.cells.open = {0};
  m.cells.sealed = {1};
  const Eigen::VectorXd mu = m.trend(20, 3);
  EXPECT_NEAR(mu(0), std::exp(-1.0), 1e-15);
  EXPECT_NEAR(mu(1), -0.5 * std::exp(-1.0), 1e-15);
  EXPECT_EQ(mu(2), 0.0);
}
