#include "assim/model_error.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace assim {

namespace {
std::pair<int, int> parse_range(const std::string& t, const std::string& item) {
  const auto colon = t.find(':');
  try {
    std::size_t used = 0;
    if (colon == std::string::npos) {
      const int v = std::stoi(t, &used);
      if (used != t.size()) throw std::invalid_argument("trailing");
      return {v, v};
    }
    const std::string a = t.substr(0, colon), b = t.substr(colon + 1);
    const int lo = std::stoi(a, &used);
    if (used != a.size()) throw std::invalid_argument("trailing");
    const int hi = std::stoi(b, &used);
    if (used != b.size()) throw std::invalid_argument("trailing");
    if (hi < lo) throw std::invalid_argument("reversed");
    return {lo, hi};
  } catch (const std::exception&) {
    throw std::invalid_argument("cell item '" + item +
                                "': expected I,J with numbers or ranges a:b (1-based)");
  }
}
std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t()"), e = s.find_last_not_of(" \t()");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}
}  // namespace

std::vector<int> parse_cells(const std::string& text, int nx, int ny) {
  std::vector<int> cells;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ';')) {
    const std::string it = trim(item);
    if (it.empty()) continue;
    const auto comma = it.find(',');
    if (comma == std::string::npos)
      throw std::invalid_argument("cell item '" + it + "': expected I,J (1-based)");
    const auto [i0, i1] = parse_range(trim(it.substr(0, comma)), it);
    const auto [j0, j1] = parse_range(trim(it.substr(comma + 1)), it);
    if (i0 < 1 || i1 > nx || j0 < 1 || j1 > ny)
      throw std::invalid_argument("cell item '" + it + "' is outside the " + std::to_string(nx) +
                                  " x " + std::to_string(ny) + " grid (1-based)");
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) {
        const int c = (i - 1) + nx * (j - 1);
        bool dup = false;
        for (int x : cells) dup = dup || x == c;
        if (!dup) cells.push_back(c);
      }
  }
  return cells;
}

Eigen::VectorXd CovarianceMethod::trend(int step, int cells_count) const {
  Eigen::VectorXd mu = Eigen::VectorXd::Zero(cells_count);
  if (mode != "trend") return mu;
  // seed eq. 7.13, as the signed mean of the parameter error (see model_error.hpp)
  for (int c : cells.open) mu(c) += c1 * std::exp(-step / tau1);
  for (int c : cells.sealed) mu(c) -= c2 * std::exp(-step / tau2);
  return mu;
}

Eigen::VectorXd CovarianceMethod::extra_sd(int step, int cells_count) const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(cells_count);
  if (mode != "variance") return v;
  for (int c : cells.open) v(c) += c1 * std::exp(-step / tau1);
  for (int c : cells.sealed) v(c) += c2 * std::exp(-step / tau2);
  return v.cwiseSqrt();
}

ModelError::ModelError(GaussianField parameter_field, int parameters, int states, double state_sd,
                       CovarianceMethod method)
    : field_(std::move(parameter_field)),
      has_field_(field_.size() > 0),
      parameters_(parameters),
      states_(states),
      state_sd_(state_sd),
      method_(std::move(method)) {
  if (has_field_ && field_.size() != parameters)
    throw std::invalid_argument("ModelError: parameter field size differs from parameters");
}

Eigen::MatrixXd ModelError::sample(int step, Eigen::Index members, const Eigen::VectorXd& r_var,
                                   double data_factor, Rng& rng) const {
  const Eigen::Index nd = r_var.size();
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(parameters_ + states_ + nd, members);
  if (has_field_) w.topRows(parameters_) = field_.sample(rng, members);
  w.topRows(parameters_).colwise() += method_.trend(step, parameters_);
  w.topRows(parameters_) +=
      method_.extra_sd(step, parameters_).asDiagonal() * rng.normal_matrix(parameters_, members);
  if (state_sd_ > 0)
    w.middleRows(parameters_, states_) = state_sd_ * rng.normal_matrix(states_, members);
  if (data_factor > 0)
    w.bottomRows(nd) =
        (data_factor * r_var).cwiseSqrt().asDiagonal() * rng.normal_matrix(nd, members);
  return w;
}

}  // namespace assim
