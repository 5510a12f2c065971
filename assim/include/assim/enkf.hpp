#pragma once
// Ensemble Kalman filter analysis (seed eqs. 7.5-7.11) on the augmented state x = [m; s; d]
// (seed 7.3): parameters, dynamic states and predicted data stacked in the columns of one
// n x N matrix, the predicted data being its last nd rows, so H = [0 | I] (seed 7.6).
//
//   x_j^a = x_j^f + K (d_j - H x_j^f),   K = C H^T (H C H^T + R)^-1,   C = A A^T / (N - 1)
//
// computed in the ensemble subspace: with S = R^-1/2 H A / sqrt(N-1) (nd x N, data scaled by
// their standard deviations) the update is X += A S^T G R^-1/2 (D - H X) / sqrt(N-1) with
// G = (S S^T + I)^-1. Nothing n x n is ever formed.
//   exact: G by Cholesky of the nd x nd matrix S S^T + I (used when nd < N);
//   svd:   thin SVD S = U Sigma V^T truncated to the leading singular values holding
//          `svd_energy` of sum sigma^2, S replaced by its truncation on both sides of the
//          gain: S_r^T (S_r S_r^T + I)^-1 = V_r diag(s / (1 + s^2)) U_r^T (Woodbury); exact
//          when nothing is truncated (any nd), O(nd N^2).
// R is diagonal (independent measurement errors, seed 7.4.1). Perturbed observations
// (stochastic EnKF, Burgers et al.): d_j = d_obs + eps_j, eps_j ~ N(0, alpha R).
// ES-MDA (Emerick & Reynolds 2013) is the same analysis with R inflated by alpha_i, the
// alpha_i of the iterations satisfying sum 1/alpha_i = 1.
#include <string>

#include <Eigen/Dense>

#include "assim/random.hpp"

namespace assim {

struct AnalysisOptions {
  std::string solve = "auto";  // "auto" (exact when nd < N, else svd) | "exact" | "svd"
  double svd_energy = 0.99;    // fraction of sum sigma^2 kept by the svd solve, (0, 1]
  double alpha = 1.0;          // observation-error inflation (ES-MDA), >= 1
};

struct AnalysisReport {
  std::string solve;  // the one used
  int rank = 0;       // singular values kept (svd) or nd (exact)
  double seconds = 0;
};

// Perturbed observations (nd x N): d_obs + sqrt(alpha r_var) z, z from `rng` column by column.
Eigen::MatrixXd perturb_observations(const Eigen::VectorXd& d_obs, const Eigen::VectorXd& r_var,
                                     Eigen::Index members, double alpha, Rng& rng);

// Updates X (n x N, last nd = D.rows() rows are the predicted data) in place with the given
// perturbed observations D (nd x N) and observation variances r_var (nd, > 0). Throws
// std::invalid_argument on inconsistent sizes, N < 2, non-positive or non-finite variances.
AnalysisReport enkf_analysis(Eigen::MatrixXd& X, const Eigen::MatrixXd& D,
                             const Eigen::VectorXd& r_var, const AnalysisOptions& options = {});

// ES-MDA inflation factors: `count` equal factors alpha_i = count (sum 1/alpha_i = 1).
Eigen::VectorXd esmda_alphas(int count);

// Ensemble mean and anomalies of the columns.
Eigen::VectorXd ensemble_mean(const Eigen::MatrixXd& X);
Eigen::MatrixXd anomalies(const Eigen::MatrixXd& X);

}  // namespace assim
