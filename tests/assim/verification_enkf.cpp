// [verification] The EnKF analysis against the Kalman filter on a linear Gaussian model
// (DESIGN 7, issue 5). Tolerances are Monte Carlo errors derived from the ensemble size,
// not tuned: with N members, the standard error of a mean is sqrt(P_ii / N) and that of a
// sample covariance element sqrt((P_ij^2 + P_ii P_jj) / N) (Gaussian fourth moments); we
// allow kSigmas = 4 of them (a fixed seed makes the test deterministic; 4 sigma would be
// exceeded by chance in ~6e-5 of the elements of an unseeded run).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "assim/enkf.hpp"
#include "assim/random.hpp"
#include "support/tolerances.hpp"

using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {
constexpr double kSigmas = 4.0;
constexpr int kMembers = 2000;

MatrixXd sample_cov(const MatrixXd& X) {
  const MatrixXd A = assim::anomalies(X);
  return A * A.transpose() / (X.cols() - 1.0);
}

// Linear model: 4 states, x_{k+1} = F x_k + w (Q), observed y = Hobs x + v (R), 2 data.
struct Linear {
  MatrixXd F, Q, Hobs;
  VectorXd r;
  Linear() {
    F = MatrixXd::Identity(4, 4);
    F(0, 1) = 0.3;
    F(2, 3) = -0.2;
    F(1, 2) = 0.1;
    Q = 0.05 * MatrixXd::Identity(4, 4);
    Q(0, 1) = Q(1, 0) = 0.02;
    Hobs = MatrixXd::Zero(2, 4);
    Hobs(0, 0) = 1;
    Hobs(0, 2) = 0.5;
    Hobs(1, 3) = 1;
    Hobs(1, 1) = -0.4;
    r = VectorXd(2);
    r << 0.1, 0.2;
  }
};
}  // namespace

TEST(EnkfVerification, ThreeCyclesMatchKalmanFilter) {
  const Linear L;
  VectorXd mu(4);
  mu << 1, -1, 0.5, 2;
  MatrixXd P(4, 4);
  P << 1.0, 0.3, 0.1, 0.0, 0.3, 0.8, 0.0, 0.2, 0.1, 0.0, 0.5, 0.1, 0.0, 0.2, 0.1, 0.7;
  assim::Rng rng({11, 1});
  const MatrixXd Lp = P.llt().matrixL();
  MatrixXd X = (Lp * rng.normal_matrix(4, kMembers)).colwise() + mu;
  const MatrixXd Lq = L.Q.llt().matrixL();
  const VectorXd obs[3] = {(VectorXd(2) << 1.4, 1.5).finished(),
                           (VectorXd(2) << 1.0, 2.6).finished(),
                           (VectorXd(2) << 0.2, 2.2).finished()};
  for (int k = 0; k < 3; ++k) {
    // forecast: KF and ensemble
    mu = L.F * mu;
    P = L.F * P * L.F.transpose() + L.Q;
    X = L.F * X + Lq * rng.normal_matrix(4, kMembers);
    // analysis: KF
    const MatrixXd Rm = L.r.asDiagonal();
    const MatrixXd K = P * L.Hobs.transpose() * (L.Hobs * P * L.Hobs.transpose() + Rm).inverse();
    mu = mu + K * (obs[k] - L.Hobs * mu);
    P = (MatrixXd::Identity(4, 4) - K * L.Hobs) * P;
    // analysis: EnKF on the augmented [x; Hx]
    MatrixXd Xa(6, kMembers);
    Xa << X, L.Hobs * X;
    const MatrixXd D = assim::perturb_observations(obs[k], L.r, kMembers, 1.0, rng);
    const auto rep = assim::enkf_analysis(Xa, D, L.r);
    EXPECT_EQ(rep.solve, "exact");
    X = Xa.topRows(4);
  }
  const VectorXd m = assim::ensemble_mean(X);
  const MatrixXd C = sample_cov(X);
  for (int i = 0; i < 4; ++i) {
    const double se = std::sqrt(P(i, i) / kMembers);
    EXPECT_NEAR(m(i), mu(i), kSigmas * se) << "mean " << i;
    for (int j = 0; j < 4; ++j) {
      const double sec = std::sqrt((P(i, j) * P(i, j) + P(i, i) * P(j, j)) / kMembers);
      EXPECT_NEAR(C(i, j), P(i, j), kSigmas * sec) << "cov " << i << "," << j;
    }
  }
  std::cout << "KF mean " << mu.transpose() << "\nEnKF mean " << m.transpose() << "\n";
}

TEST(EnkfVerification, ZeroInnovationLeavesEnsembleUnchanged) {
  assim::Rng rng({12});
  const MatrixXd X0 = rng.normal_matrix(30, 50);
  // Every member's perturbed observation equals its own prediction: d_j - H x_j = 0, so the
  // analysis adds A W with W = 0 exactly: bit-identical.
  MatrixXd X = X0;
  const VectorXd r = VectorXd::Constant(5, 0.3);
  assim::enkf_analysis(X, X0.bottomRows(5), r);
  EXPECT_EQ((X - X0).cwiseAbs().maxCoeff(), 0.0);
  // Unperturbed observations equal to the mean prediction: the mean does not move (round-
  // off), the spread shrinks.
  X = X0;
  const MatrixXd D = assim::ensemble_mean(X0.bottomRows(5)).replicate(1, 50);
  assim::enkf_analysis(X, D, r);
  EXPECT_LT((assim::ensemble_mean(X) - assim::ensemble_mean(X0)).cwiseAbs().maxCoeff(),
            fracpipe::tol::kRoundOff);
  EXPECT_LT(assim::anomalies(X).squaredNorm(), assim::anomalies(X0).squaredNorm());
}

TEST(EnkfVerification, PerturbedObservationsHaveCovarianceR) {
  assim::Rng rng({13});
  VectorXd d(3), r(3);
  d << 10, -2, 0.5;
  r << 4.0, 0.25, 1e-4;
  const MatrixXd D = assim::perturb_observations(d, r, kMembers, 1.0, rng);
  const VectorXd m = assim::ensemble_mean(D);
  const MatrixXd C = sample_cov(D);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(m(i), d(i), kSigmas * std::sqrt(r(i) / kMembers));
    for (int j = 0; j < 3; ++j) {
      const double Rij = i == j ? r(i) : 0.0;
      EXPECT_NEAR(C(i, j), Rij, kSigmas * std::sqrt((Rij * Rij + r(i) * r(j)) / kMembers));
    }
  }
  // ES-MDA inflation scales the covariance by alpha.
  assim::Rng rng2({13});
  const MatrixXd D4 = assim::perturb_observations(d, r, kMembers, 4.0, rng2);
  const MatrixXd e1 = D.colwise() - d, e4 = D4.colwise() - d;
  EXPECT_LT((e4 - 2.0 * e1).cwiseAbs().maxCoeff(),
            fracpipe::tol::kRoundOff * e4.cwiseAbs().maxCoeff());
  EXPECT_DOUBLE_EQ(assim::esmda_alphas(4).cwiseInverse().sum(), 1.0);
}

TEST(EnkfVerification, SvdEqualsExactWhenNothingTruncated) {
  for (const int nd : {8, 60}) {  // fewer data than members, and more
    assim::Rng rng({14, static_cast<std::uint64_t>(nd)});
    const int N = 40;
    MatrixXd X0 = rng.normal_matrix(100 + nd, N);
    X0.bottomRows(nd) *= 3.0;
    const VectorXd r = VectorXd::LinSpaced(nd, 0.5, 2.0);
    const MatrixXd D = assim::perturb_observations(VectorXd::Zero(nd), r, N, 1.0, rng);
    MatrixXd Xe = X0, Xs = X0;
    assim::AnalysisOptions ex, sv;
    ex.solve = "exact";
    sv.solve = "svd";
    sv.svd_energy = 1.0;
    assim::enkf_analysis(Xe, D, r, ex);
    const auto rep = assim::enkf_analysis(Xs, D, r, sv);
    EXPECT_EQ(rep.rank, std::min(nd, N - 1));  // anomalies have rank N - 1
    EXPECT_LT((Xe - Xs).cwiseAbs().maxCoeff() / (Xe - X0).cwiseAbs().maxCoeff(), 1e-10)
        << "nd = " << nd;
    // truncation keeps fewer singular values and changes the result
    sv.svd_energy = 0.9;
    MatrixXd Xt = X0;
    EXPECT_LT(assim::enkf_analysis(Xt, D, r, sv).rank, rep.rank);
  }
}

// ES-MDA's situation (SPE9: 612 correlated data, 12 members): many data from few
// parameters, so S has a few large singular values and a tail of moderate ones. Dropping
// the tail (energy 0.99) must leave the update close to the exact one: each dropped
// direction contributes with weight s / (1 + s^2) in both. (Before 2026-12-13 the svd solve
// kept the full S^T in front of the truncated inverse, weight s for a dropped direction,
// and moved the SPE9 parameters by tens where the exact gain moved them by < 0.3.)
TEST(EnkfVerification, TruncatedSvdStaysCloseToExactWithManyCorrelatedData) {
  assim::Rng rng({15});
  const int P = 5, nd = 600, N = 12;
  const MatrixXd G = rng.normal_matrix(nd, P) * 1000.0;  // data = G m + model noise
  MatrixXd X(P + nd, N);
  X.topRows(P) = 0.5 * rng.normal_matrix(P, N);
  X.bottomRows(nd) = G * X.topRows(P) + 27.0 * rng.normal_matrix(nd, N);  // tail s ~ 10
  const VectorXd r = VectorXd::Constant(nd, 100.0);                       // sd 10
  const VectorXd m_true = VectorXd::Zero(P);
  // plus a part no parameter explains (SPE9: the nonlinear response), 30 per datum
  const VectorXd bias = 30.0 * rng.normal_matrix(nd, 1).col(0);
  const MatrixXd D = assim::perturb_observations(G * m_true + bias, r, N, 4.0, rng);
  MatrixXd Xe = X, Xs = X;
  assim::AnalysisOptions ex, sv;
  ex.solve = "exact";
  ex.alpha = sv.alpha = 4.0;
  sv.solve = "svd";
  sv.svd_energy = 0.99;
  assim::enkf_analysis(Xe, D, r, ex);
  const auto rep = assim::enkf_analysis(Xs, D, r, sv);
  const VectorXd de = Xe.topRows(P).rowwise().mean() - X.topRows(P).rowwise().mean();
  const VectorXd ds = Xs.topRows(P).rowwise().mean() - X.topRows(P).rowwise().mean();
  std::printf("rank %d of %d; exact mean update %.4g, truncated %.4g, difference %.3g\n", rep.rank,
              N - 1, de.norm(), ds.norm(), (ds - de).norm());
  EXPECT_LT(rep.rank, N - 1);  // something was truncated
  // Measured: difference 3.3e-4 of an update of 0.392 (0.08 %); the old formula: 0.029 (7 %).
  EXPECT_LT((ds - de).norm(), 0.01 * de.norm());
}

TEST(EnkfVerification, RejectsBadInput) {
  MatrixXd X = MatrixXd::Ones(5, 1);
  EXPECT_THROW(assim::enkf_analysis(X, MatrixXd::Ones(2, 1), VectorXd::Ones(2)),
               std::invalid_argument);
  X = MatrixXd::Random(5, 4);
  EXPECT_THROW(assim::enkf_analysis(X, MatrixXd::Ones(2, 4), -VectorXd::Ones(2)),
               std::invalid_argument);
  EXPECT_THROW(assim::enkf_analysis(X, MatrixXd::Ones(2, 3), VectorXd::Ones(2)),
               std::invalid_argument);
}
