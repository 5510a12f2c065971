#include "assim/grf.hpp"

#include <cmath>
#include <stdexcept>

namespace assim {

Eigen::MatrixXd gaussian_covariance(int nx, int ny, double dx, double dy, double sigma,
                                    double range) {
  if (nx < 1 || ny < 1 || !(dx > 0) || !(dy > 0) || !(sigma >= 0) || !(range > 0))
    throw std::invalid_argument("gaussian_covariance: invalid grid, sigma or range");
  const int n = nx * ny;
  Eigen::MatrixXd c(n, n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b <= a; ++b) {
      const double ddx = (a % nx - b % nx) * dx, ddy = (a / nx - b / nx) * dy;
      // seed eq. 7.12: covariance = sigma^2 (1 - gamma(L)) = sigma^2 exp(-3 L^2 / a^2)
      const double v = sigma * sigma * std::exp(-3.0 * (ddx * ddx + ddy * ddy) / (range * range));
      c(a, b) = v;
      c(b, a) = v;
    }
  return c;
}

GaussianField::GaussianField(const Eigen::MatrixXd& covariance) {
  if (covariance.rows() != covariance.cols())
    throw std::invalid_argument("GaussianField: covariance is not square");
  if (covariance.rows() == 0) return;
  if (!covariance.allFinite() || (covariance - covariance.transpose()).cwiseAbs().maxCoeff() >
                                     1e-12 * covariance.cwiseAbs().maxCoeff())
    throw std::invalid_argument("GaussianField: covariance is not symmetric and finite");
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(covariance);
  if (eig.info() != Eigen::Success)
    throw std::invalid_argument("GaussianField: eigendecomposition failed");
  const Eigen::VectorXd lam = eig.eigenvalues();
  const double scale = std::max(lam.cwiseAbs().maxCoeff(), 1e-300);
  // Round-off below -1e-10 of the largest eigenvalue is not round-off: not PSD.
  if (lam.minCoeff() < -1e-10 * scale)
    throw std::invalid_argument("GaussianField: covariance is not positive semi-definite");
  factor_ = eig.eigenvectors() * lam.cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

GaussianField::GaussianField(int nx, int ny, double dx, double dy, double sigma, double range)
    : GaussianField(gaussian_covariance(nx, ny, dx, dy, sigma, range)) {}

Eigen::MatrixXd GaussianField::sample(Rng& rng, Eigen::Index count) const {
  return factor_ * rng.normal_matrix(factor_.cols(), count);
}

}  // namespace assim
