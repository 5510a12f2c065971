#pragma once
// Acceleration of the flow-mechanics fixed point within a time step (seed 2.4.5, DESIGN
// 3.4). The coupled step is x = F(x): x the pore pressures handed to the mechanics, F(x)
// the flow's pressures once the particles have moved under x and changed the fracture
// volumes. Plain iteration of F diverges once a crack opens (the fracture volume answers a
// pressure change far more strongly than the fluid's compressibility), so each new
// iterate is built from the history of the current step.
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace fracsim {

enum class CouplingAcceleration {
  kNone,    // x <- w F(x) + (1 - w) x with the fixed factor w
  kAitken,  // w from the last two residuals (Irons and Tuck 1969; Kuettler and Wall 2008)
  kIqnIls,  // interface quasi-Newton, inverse Jacobian by least squares (Degroote,
            // Bathe and Vierendeels 2009), from all residuals of the step
};

CouplingAcceleration parse_coupling_acceleration(const std::string& name);

// Whether a fixed-point iteration has stalled, from the change of each iteration so far
// (oldest first): at least `start` iterations, and the smallest change of the last `window`
// is not below half the smallest before them.
bool coupling_stalled(const std::vector<double>& changes, int start = 15, int window = 8);

class FixedPointAccelerator {
 public:
  // restart_stagnant (iqn-ils): a quasi-Newton step that leaves the residual as it was drops
  // the history (restarts()).
  FixedPointAccelerator(CouplingAcceleration method, double relaxation, int max_columns = 30,
                        bool restart_stagnant = false);
  // Forget the history: the next call is the first iteration of a new fixed point.
  void reset();
  // `x` was the input of F and `fx` = F(x); `x` becomes the next iterate. The first
  // iteration (and every one without history) moves `x` by `relaxation` (F(x) - x).
  void next(std::vector<double>& x, const std::vector<double>& fx);
  // Columns of the quasi-Newton history in use after the last call (0 for the others).
  int columns() const { return columns_used_; }
  // Times the quasi-Newton step was not finite or too large (over 1e3 x the residual's scale)
  // and a relaxed step was taken instead.
  long fallbacks() const { return fallbacks_; }
  // Times a quasi-Newton step left the residual unchanged and the history was dropped.
  long restarts() const { return restarts_; }

 private:
  CouplingAcceleration method_;
  double relaxation_, omega_;
  int max_columns_, iteration_ = 0, columns_used_ = 0;
  long fallbacks_ = 0, restarts_ = 0;
  bool restart_stagnant_ = false;
  bool last_was_qn_ = false;  // the last call took a quasi-Newton step
  Eigen::VectorXd r_prev_, fx_prev_;
  std::vector<Eigen::VectorXd> dr_, dfx_;  // newest last
};

}  // namespace fracsim
