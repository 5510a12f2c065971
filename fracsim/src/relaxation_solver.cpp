// The seed's reference scheme: damped pseudo-dynamics (seed eqs. 1.9-1.12 with the viscous
// damping force of eq. 2.18) run until the net forces vanish. Explicit, matrix-free: the
// forces come from the same kernels as the direct solver's matrix, so the two solvers can
// be compared on the same equilibrium (bench/bench_mechanics.cpp).
#include <algorithm>
#include <cmath>

#include <spdlog/spdlog.h>

#include "fracsim/mechanics.hpp"

namespace fracsim {
namespace {

class RelaxationSolver final : public MechanicsSolver {
 public:
  explicit RelaxationSolver(const RelaxationOptions& o) : opt_(o) {}
  std::string name() const override { return "relaxation"; }

  SolveStats solve(const Model& m, Eigen::VectorXd& u) override {
    SolveStats st;
    if (u.size() != m.dofs()) u = Eigen::VectorXd::Zero(m.dofs());
    // Fictitious masses from the Gershgorin row sums of the stiffness, so the explicit
    // step dt = 1 is stable for every mode (largest eigenvalue of M^-1 K <= 2 < 4).
    const Eigen::VectorXd mass = 0.5 * row_sums(m);
    Eigen::VectorXd v = Eigen::VectorXd::Zero(m.dofs());
    double load = 0;
    Eigen::VectorXd r = residual(m, u, &load);
    Eigen::VectorXd r_prev = r, u_prev = u;
    double c = opt_.damping > 0 ? opt_.damping : 0.1;
    for (long sweep = 1; sweep <= opt_.max_sweeps; ++sweep) {
      // seed 1.11-1.12 with damping (2.18): v <- (1 - c) v + F / m; u <- u + v.
      v = (1.0 - c) * v + r.cwiseQuotient(mass);
      u += v;
      r = residual(m, u, &load);
      if (sweep % opt_.check_every == 0) {
        const double rel = load > 0 ? r.norm() / load : r.norm();
        st.iterations = sweep;
        st.residual = rel;
        if (!std::isfinite(rel)) {
          st.converged = false;
          spdlog::error("relaxation diverged at sweep {}", sweep);
          return st;
        }
        if (rel < opt_.tolerance) return st;
        if (opt_.damping <= 0) {
          // Adaptive damping (Underwood): critical damping of the mode the solution is
          // currently moving in, from the Rayleigh quotient of the last increment.
          const Eigen::VectorXd du = u - u_prev;
          const double num = du.dot(r_prev - r);
          const double den = du.dot(mass.cwiseProduct(du));
          if (num > 0 && den > 0) c = std::clamp(2.0 * std::sqrt(num / den), 1e-4, 0.9);
        }
        u_prev = u;
        r_prev = r;
      }
    }
    st.iterations = opt_.max_sweeps;
    st.residual = relative_residual(m, u);
    st.converged = st.residual < opt_.tolerance;
    if (!st.converged)
      spdlog::warn("relaxation stopped after {} sweeps at relative residual {:.3g}",
                   opt_.max_sweeps, st.residual);
    return st;
  }

 private:
  static Eigen::VectorXd row_sums(const Model& m) {
    Eigen::VectorXd s(m.dofs());
    for (int d = 0; d < m.dofs(); ++d) s[d] = m.anchor(d);
    const auto& bonds = m.packing().bonds;
    for (int b = 0; b < m.bonds(); ++b) {
      const Bond& bd = bonds[b];
      const int idx[6] = {3 * bd.i, 3 * bd.i + 1, 3 * bd.i + 2,
                          3 * bd.j, 3 * bd.j + 1, 3 * bd.j + 2};
      if (m.state[b] == BondState::kIntact) {
        const auto k = beam_stiffness(m.nx(b), m.ny(b), m.section(b));
        for (int r = 0; r < 6; ++r)
          for (int c = 0; c < 6; ++c) s[idx[r]] += std::abs(k[r * 6 + c]);
      } else if (m.contacts_enabled) {
        const double kn = m.section(b).axial_stiffness();
        const double g[6] = {-m.nx(b), -m.ny(b), 0, m.nx(b), m.ny(b), 0};
        for (int r = 0; r < 6; ++r)
          for (int c = 0; c < 6; ++c) s[idx[r]] += kn * std::abs(g[r] * g[c]);
      }
    }
    for (const Tether& t : m.tethers) s[t.dof] += t.stiffness;
    if (m.walls.enabled)
      for (int w = 0; w < 4; ++w) {
        const auto e = Model::wall_normal(w);
        for (int i : m.wall_candidates(w)) s[3 * i + (e[0] != 0 ? 0 : 1)] += m.wall_stiffness();
      }
    return s;
  }
  RelaxationOptions opt_;
};

}  // namespace

std::unique_ptr<MechanicsSolver> make_relaxation_solver(const RelaxationOptions& o) {
  return std::make_unique<RelaxationSolver>(o);
}

}  // namespace fracsim
