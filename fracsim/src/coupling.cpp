#include "fracsim/coupling.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fracsim {

CouplingAcceleration parse_coupling_acceleration(const std::string& name) {
  if (name == "none") return CouplingAcceleration::kNone;
  if (name == "aitken") return CouplingAcceleration::kAitken;
  if (name == "iqn-ils") return CouplingAcceleration::kIqnIls;
  throw std::invalid_argument("unknown coupling acceleration '" + name + "'");
}

bool coupling_stalled(const std::vector<double>& changes, int start, int window) {
  const int n = static_cast<int>(changes.size());
  if (window < 1 || n < std::max(start, window + 1)) return false;
  const auto split = changes.end() - window;
  return *std::min_element(split, changes.end()) > 0.5 * *std::min_element(changes.begin(), split);
}

FixedPointAccelerator::FixedPointAccelerator(CouplingAcceleration method, double relaxation,
                                             int max_columns, bool restart_stagnant)
    : method_(method),
      relaxation_(relaxation),
      omega_(relaxation),
      max_columns_(max_columns),
      restart_stagnant_(restart_stagnant) {}

void FixedPointAccelerator::reset() {
  iteration_ = 0;
  columns_used_ = 0;
  omega_ = relaxation_;
  last_was_qn_ = false;
  dr_.clear();
  dfx_.clear();
}

void FixedPointAccelerator::next(std::vector<double>& x, const std::vector<double>& fx) {
  const Eigen::Index n = static_cast<Eigen::Index>(x.size());
  Eigen::Map<Eigen::VectorXd> xv(x.data(), n);
  const Eigen::Map<const Eigen::VectorXd> fv(fx.data(), n);
  const Eigen::VectorXd r = fv - xv;
  const int it = iteration_++;
  columns_used_ = 0;
  if (it == 0) {
    // The first step is relaxed too: a full one (x = F(x)) overshot where a crack's volume
    // answers the pressure strongly, and the quasi-Newton least squares then started from
    // that point (measured on the six-cluster scene at 21 027 discs, first 66 s: 2 058
    // passes with 24 rounds at the 30-iteration cap, against 1 250 passes and none).
    xv += relaxation_ * r;
  } else if (method_ == CouplingAcceleration::kIqnIls && restart_stagnant_ && last_was_qn_ &&
             std::isfinite(r.norm()) && (r - r_prev_).norm() < 1e-3 * r.norm()) {
    // The last quasi-Newton step left the residual as it was (changed by less than 1e-3 of
    // itself): the secant model has put its root where F does not have one (F jumps where
    // a set switches: throats wet or dry, contacts, cavitated pores), and its next column
    // would be that noise. Its history is dropped and a relaxed step taken; the model is
    // rebuilt from there. Without this the model returned the same iterate three times
    // over, then a step that threw the pressure change to 62 (traced:
    // cases/ch3/test/two_laterals_offset_100ft.yaml at t = 37.98 s). A residual that grows
    // is not such a sign: on a map with stiff modes the quasi-Newton residual is not
    // monotone while it converges (Coupling.QuasiNewtonConvergesWherePlainIterationDiverges).
    ++restarts_;
    dr_.clear();
    dfx_.clear();
    xv += relaxation_ * r;
    last_was_qn_ = false;
  } else if (method_ == CouplingAcceleration::kIqnIls) {
    dr_.push_back(r - r_prev_);
    dfx_.push_back(fv - fx_prev_);
    if (static_cast<int>(dr_.size()) > max_columns_) {
      dr_.erase(dr_.begin());
      dfx_.erase(dfx_.begin());
    }
    // Least squares min |V a + r| over the differences, newest first; a column that adds
    // no new direction (its part orthogonal to the newer ones is below 1e-10 of its norm)
    // is left out, as the method's QR filter does (Haelterman et al. 2016).
    const int q = static_cast<int>(dr_.size());
    std::vector<Eigen::VectorXd> qcols;
    std::vector<int> kept;
    Eigen::MatrixXd R = Eigen::MatrixXd::Zero(q, q);
    for (int c = q - 1; c >= 0; --c) {
      Eigen::VectorXd v = dr_[c];
      const double norm0 = v.norm();
      if (!(norm0 > 0) || !std::isfinite(norm0)) continue;
      const int k = static_cast<int>(qcols.size());
      for (int j = 0; j < k; ++j) {  // modified Gram-Schmidt, twice for safety
        const double h = qcols[j].dot(v);
        R(j, k) = h;
        v -= h * qcols[j];
      }
      for (int j = 0; j < k; ++j) {
        const double h = qcols[j].dot(v);
        R(j, k) += h;
        v -= h * qcols[j];
      }
      const double rn = v.norm();
      if (rn < 1e-10 * norm0) {
        for (int j = 0; j < k; ++j) R(j, k) = 0;
        continue;
      }
      R(k, k) = rn;
      qcols.push_back(v / rn);
      kept.push_back(c);
    }
    const int k = static_cast<int>(qcols.size());
    Eigen::VectorXd rhs(k);
    for (int j = 0; j < k; ++j) rhs[j] = -qcols[j].dot(r);
    const Eigen::VectorXd a = R.topLeftCorner(k, k).triangularView<Eigen::Upper>().solve(rhs);
    Eigen::VectorXd step = fv - xv;  // x_new = F(x) + W a = x + r + W a
    for (int j = 0; j < k; ++j) step += a[j] * dfx_[kept[j]];
    const double size = step.norm(), scale = std::max(fv.norm(), r.norm());
    if (k > 0 && std::isfinite(size) && size <= 1e3 * scale) {
      xv += step;
      columns_used_ = k;
      last_was_qn_ = true;
    } else {
      ++fallbacks_;
      xv += relaxation_ * r;
      last_was_qn_ = false;
    }
  } else {
    double w = relaxation_;
    if (method_ == CouplingAcceleration::kAitken && it >= 2) {
      const Eigen::VectorXd d = r - r_prev_;
      const double dd = d.squaredNorm();
      if (dd > 0) w = std::clamp(-omega_ * r_prev_.dot(d) / dd, 0.02, 1.0);
    }
    omega_ = w;
    xv += w * r;
  }
  r_prev_ = r;
  fx_prev_ = fv;
}

}  // namespace fracsim
