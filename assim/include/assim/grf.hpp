#pragma once
// Gaussian random fields on a 2D Cartesian grid with the Gaussian variogram (seed eq. 7.12):
//   gamma(L) = 1 - exp(-3 L^2 / a^2),  covariance C(L) = sigma^2 exp(-3 L^2 / a^2),
// a = practical range (correlation 5% at L = a). Fields are sampled as mean + B z with
// B = V sqrt(Lambda) from the symmetric eigendecomposition of the cell covariance matrix
// (n x n, n = cells; meant for the small grids of chapter 7: 400 cells factor in ~40 ms).
// The eigendecomposition is used instead of Cholesky because the Gaussian covariance is
// numerically singular for ranges of a few cells (eigenvalues down to -1e-15 sigma^2);
// negative round-off eigenvalues are set to 0, so B B^T = C to round-off.
#include <Eigen/Dense>

#include "assim/random.hpp"

namespace assim {

// Covariance matrix of the cell centres of an nx x ny grid of dx x dy cells.
Eigen::MatrixXd gaussian_covariance(int nx, int ny, double dx, double dy, double sigma,
                                    double range);

class GaussianField {
 public:
  // covariance: symmetric positive semi-definite (throws std::invalid_argument otherwise).
  explicit GaussianField(const Eigen::MatrixXd& covariance);
  GaussianField(int nx, int ny, double dx, double dy, double sigma, double range);
  Eigen::Index size() const { return factor_.rows(); }
  // `count` zero-mean samples as columns (size x count), from standard normals drawn column
  // by column.
  Eigen::MatrixXd sample(Rng& rng, Eigen::Index count) const;
  const Eigen::MatrixXd& factor() const { return factor_; }  // B, B B^T = C

 private:
  Eigen::MatrixXd factor_;
};

}  // namespace assim
