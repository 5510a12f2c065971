#pragma once
// Model error w_j of seed eq. 7.4 on the augmented state, with the covariance-matrix method
// (seed 7.3, eq. 7.13).
//
// Psi is block diagonal: parameters (Psi_0 = sigma^2 [C] from the Gaussian variogram),
// dynamic states (diagonal, `state_sd`), data (diagonal, `data_factor` x R).
// Eq. 7.13 adds c1 exp(-t/tau1) on the open-fracture cells and subtracts c2 exp(-t/tau2) on
// the sealed ones. Read as a change of the variance it cannot hold: with the seed's own
// numbers (sigma = 0.2, c2 = 0.5) Psi(l, l) = 0.04 - 0.5 < 0, and a larger variance is
// symmetric and cannot tell an open fracture (ln k up) from a sealed one (ln k down). What
// the seed's results show (points on the open fracture overshoot high in the first cycles
// "due to the large uncertainty value c1 = 1" and then settle; the sealed point "keeps
// decreasing" towards its value) is a signed, decaying trend. So here the terms are the mean
// of the parameter part of w at assimilation step t (t = cycle index, from 0):
//   w_m ~ N(mu_t, Psi_0),  mu_t(l) = +c1 e^{-t/tau1} (open), -c2 e^{-t/tau2} (sealed), 0 else
// The data correct the trend where the fracture is not (a wrong hypothesis): that is what
// the two ranking criteria of the hypotheses measure.
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "assim/grf.hpp"

namespace assim {

struct FractureCells {
  std::vector<int> open;  // cell indices (i + nx j), 0-based
  std::vector<int> sealed;
};

// "10:18,5; 2:12,2": items separated by ';', each "I,J" with 1-based column I and row J
// (the seed's (x, y) notation), each of them a number or an inclusive range a:b.
// Throws std::invalid_argument naming the item for bad syntax or cells outside the grid.
std::vector<int> parse_cells(const std::string& text, int nx, int ny);

struct CovarianceMethod {
  // "trend": the terms are the signed mean of w_m (above); "variance": they are added to
  // the diagonal of Psi on both kinds of cells (the sign of the sealed term cannot be kept:
  // a variance must stay >= 0), so the data decide the direction.
  std::string mode = "trend";
  double c1 = 0, tau1 = 20;  // open fractures
  double c2 = 0, tau2 = 20;  // sealed fractures
  FractureCells cells;
  // mu_t over the parameters (size `cells`).
  Eigen::VectorXd trend(int step, int cells) const;
  // Extra standard deviation per cell (variance mode; zeros in trend mode).
  Eigen::VectorXd extra_sd(int step, int cells) const;
};

class ModelError {
 public:
  // parameter_field: Psi_0 (may be empty: no random parameter error).
  ModelError(GaussianField parameter_field, int parameters, int states, double state_sd,
             CovarianceMethod method);
  // w for `members` members at step t on [m; s; d] (nd data with variances r_var, scaled by
  // data_factor; 0 leaves the data block unperturbed).
  Eigen::MatrixXd sample(int step, Eigen::Index members, const Eigen::VectorXd& r_var,
                         double data_factor, Rng& rng) const;
  const CovarianceMethod& method() const { return method_; }

 private:
  GaussianField field_;
  bool has_field_;
  int parameters_, states_;
  double state_sd_;
  CovarianceMethod method_;
};

}  // namespace assim
