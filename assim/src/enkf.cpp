#include "assim/enkf.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace assim {

Eigen::VectorXd ensemble_mean(const Eigen::MatrixXd& X) {
  return X.rowwise().mean();
}

Eigen::MatrixXd anomalies(const Eigen::MatrixXd& X) {
  return X.colwise() - X.rowwise().mean();
}

Eigen::MatrixXd perturb_observations(const Eigen::VectorXd& d_obs, const Eigen::VectorXd& r_var,
                                     Eigen::Index members, double alpha, Rng& rng) {
  if (d_obs.size() != r_var.size())
    throw std::invalid_argument("perturb_observations: d_obs and r_var differ in size");
  const Eigen::VectorXd sd = (alpha * r_var).cwiseSqrt();
  Eigen::MatrixXd D = rng.normal_matrix(d_obs.size(), members);
  D = (sd.asDiagonal() * D).colwise() + d_obs;
  return D;
}

AnalysisReport enkf_analysis(Eigen::MatrixXd& X, const Eigen::MatrixXd& D,
                             const Eigen::VectorXd& r_var, const AnalysisOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const Eigen::Index n = X.rows(), N = X.cols(), nd = D.rows();
  if (N < 2) throw std::invalid_argument("enkf_analysis: needs at least 2 members");
  if (D.cols() != N || r_var.size() != nd || nd > n || nd == 0)
    throw std::invalid_argument("enkf_analysis: inconsistent sizes of X, D and r_var");
  if (!(r_var.array() > 0).all() || !r_var.allFinite())
    throw std::invalid_argument("enkf_analysis: observation variances must be finite and > 0");
  if (!X.allFinite() || !D.allFinite())
    throw std::invalid_argument("enkf_analysis: non-finite ensemble or observations");
  if (!(options.alpha >= 1) || !(options.svd_energy > 0 && options.svd_energy <= 1))
    throw std::invalid_argument("enkf_analysis: alpha must be >= 1, svd_energy in (0, 1]");
  std::string solve = options.solve;
  if (solve == "auto") solve = nd < N ? "exact" : "svd";
  if (solve != "exact" && solve != "svd")
    throw std::invalid_argument("enkf_analysis: solve must be auto, exact or svd");

  const Eigen::MatrixXd A = anomalies(X);
  const double sq = std::sqrt(static_cast<double>(N - 1));
  const Eigen::VectorXd rinv_sqrt = (options.alpha * r_var).cwiseSqrt().cwiseInverse();
  // Scaled data anomalies and innovations (seed 7.7: d_j - H x_j).
  const Eigen::MatrixXd S = rinv_sqrt.asDiagonal() * A.bottomRows(nd) / sq;
  const Eigen::MatrixXd innov = rinv_sqrt.asDiagonal() * (D - X.bottomRows(nd));
  Eigen::MatrixXd W;  // N x N weights: X += A W
  AnalysisReport rep;
  rep.solve = solve;
  if (solve == "exact") {
    Eigen::MatrixXd C = S * S.transpose();
    C.diagonal().array() += 1.0;
    Eigen::LLT<Eigen::MatrixXd> llt(C);
    if (llt.info() != Eigen::Success)
      throw std::runtime_error("enkf_analysis: H C H^T + R is not positive definite");
    // X += A S^T G innov / sqrt(N - 1)
    W = S.transpose() * llt.solve(innov) / sq;
    rep.rank = static_cast<int>(nd);
  } else {
    Eigen::BDCSVD<Eigen::MatrixXd> svd(S, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd s = svd.singularValues();
    const double total = s.squaredNorm();
    Eigen::Index r = 0;
    double kept = 0;
    // Singular values at round-off of the largest (the anomalies have rank <= N - 1) carry
    // nothing and are never kept.
    const double floor = s.size() ? 1e-12 * s(0) : 0.0;
    while (r < s.size() && s(r) > floor &&
           (kept < options.svd_energy * total || options.svd_energy >= 1)) {
      kept += s(r) * s(r);
      ++r;
    }
    // The truncated S_r = U_r s_r V_r^T is used on both sides of the gain:
    // S_r^T (S_r S_r^T + I)^-1 = V_r diag(s / (1 + s^2)) U_r^T (Woodbury). Truncating only
    // the inverse and keeping the full S^T in front would give each dropped direction the
    // weight s_i instead of s_i / (1 + s_i^2): with the many correlated data of ES-MDA
    // (SPE9: 612 data, 12 members, s_i ~ 15 dropped at 0.99 energy) that blew the update
    // up by orders of magnitude. Identical to the exact solve when nothing is truncated.
    const Eigen::MatrixXd U = svd.matrixU().leftCols(r), V = svd.matrixV().leftCols(r);
    const Eigen::VectorXd g = s.head(r).array() / (1.0 + s.head(r).array().square());
    W = V * (g.asDiagonal() * (U.transpose() * innov)) / sq;
    rep.rank = static_cast<int>(r);
  }
  // An N x N weight matrix, never n x n.
  X.noalias() += A * W;
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  (void)n;
  return rep;
}

Eigen::VectorXd esmda_alphas(int count) {
  if (count < 1) throw std::invalid_argument("esmda_alphas: count must be >= 1");
  return Eigen::VectorXd::Constant(count, static_cast<double>(count));
}

}  // namespace assim
