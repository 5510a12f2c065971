// Direct equilibrium (DESIGN 3.2): K u = f with K factored once by CHOLMOD; broken bonds
// are rank-3 downdates, contacts and walls switching on/off rank-1 updates/downdates of the
// same factor (cholmod_updown), inside an active-set loop.
#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <spdlog/spdlog.h>
#include <Eigen/Sparse>

#include "common/error.hpp"
#include "fracsim/mechanics.hpp"

namespace fracsim {
namespace {

// One sparse column of an update C (C C^T is added or removed).
struct Column {
  std::array<int, 6> row{};
  std::array<double, 6> val{};
  int nnz = 0;
  void add(int r, double v) {
    if (v == 0.0) return;
    row[nnz] = r;
    val[nnz] = v;
    ++nnz;
  }
};

class DirectSolver final : public MechanicsSolver {
 public:
  explicit DirectSolver(const DirectOptions& o) : opt_(o) {
    cholmod_start(&c_);
    c_.final_ll = false;  // LDL' is what cholmod_updown works on
    c_.print = 0;
  }
  ~DirectSolver() override {
    if (L_) cholmod_free_factor(&L_, &c_);
    cholmod_finish(&c_);
  }
  std::string name() const override { return "direct"; }

  SolveStats solve(const Model& m, Eigen::VectorXd& u) override {
    SolveStats st;
    if (u.size() != m.dofs()) u = Eigen::VectorXd::Zero(m.dofs());
    const bool fresh = !L_ || model_ != &m || n_ != m.dofs() || beam_E_ != m.params().beam_E ||
                       shear_ratio_ != m.params().shear_ratio ||
                       (opt_.refactor_every > 0 && updates_since_factor_ >= opt_.refactor_every);
    if (fresh) {
      initial_active_sets(m, u);
      factorize(m);
      st.refactored = true;
    } else {
      // Bonds broken since the last solve: remove their beam stiffness (rank 3 each).
      // A bond broken under compression is at once a closed contact: add its contact
      // spring in the same pass (predicted from the last solution) instead of discovering
      // it one solve later.
      std::vector<Column> down, up;
      // Tethers (loose pieces) are appended, and dropped from the end when a step is rolled
      // back: those past the common start leave the factor and the new ones join it, a
      // diagonal entry each. (A fresh factorisation for each change cost 69 of the 70 taken
      // in the 10 303-disc sequential scene, free treatment, packing seed 13.)
      std::size_t same = 0;
      while (same < tethers_in_.size() && same < m.tethers.size() &&
             tethers_in_[same].dof == m.tethers[same].dof &&
             tethers_in_[same].stiffness == m.tethers[same].stiffness)
        ++same;
      if (same < tethers_in_.size() || same < m.tethers.size()) {
        auto columns = [same](const std::vector<Tether>& ts, std::vector<Column>& cols) {
          for (std::size_t k = same; k < ts.size(); ++k) {
            cols.emplace_back();
            cols.back().add(ts[k].dof, std::sqrt(ts[k].stiffness));
          }
        };
        columns(tethers_in_, down);
        columns(m.tethers, up);
        tethers_in_ = m.tethers;
      }
      for (int b = 0; b < m.bonds(); ++b) {
        // A bond restored by a rejected (rolled back) time step comes back as an update.
        if (!beam_in_[b] && m.state[b] == BondState::kIntact) {
          append_beam_columns(m, b, up);
          beam_in_[b] = 1;
          if (contact_in_[b]) {
            append_contact_column(m, b, down);
            contact_in_[b] = 0;
          }
          continue;
        }
        if (beam_in_[b] && m.state[b] != BondState::kIntact) {
          append_beam_columns(m, b, down);
          beam_in_[b] = 0;
          if (m.contacts_enabled && !contact_in_[b] && u.size() == m.dofs() &&
              elongation(m, b, u) < 0) {
            append_contact_column(m, b, up);
            contact_in_[b] = 1;
          }
        }
      }
      st.updates += apply(up, true);
      st.updates += apply(down, false);
    }
    for (int attempt = 0;; ++attempt) {
      active_set_passes(m, u, st);
      st.residual = relative_residual(m, u);
      // Hundreds of updates and downdates of a factor whose loose discs are held by the weak
      // anchor alone lose accuracy (measured: residual 1e-3 with a settled active set on a
      // rubblised block). Refactor once from the current active set and settle again.
      if (st.residual < kResidualLimit || attempt == 1 || updates_since_factor_ == 0) break;
      factorize(m);
      st.refactored = true;
    }
    // Still above the limit (the passes ran out): iterate on the true, unilateral residual
    // with the factor as a fixed tangent, u += K_active^-1 r(u), switching contacts as they
    // touch or part, until the residual stalls; callers hear about a residual still above
    // the limit.
    if (!(st.residual < kResidualLimit)) refine(m, u, st);
    // Passes that ran out still count as converged when the residual is below the limit.
    st.converged = st.residual < kResidualLimit;
    return st;
  }

 private:
  // Active-set passes. The energy (beams, anchors, tethers, and the penalty terms
  // 0.5 k min(0, g)^2 of contacts and walls) is strictly convex and C1, and the solve with
  // the current active set is its Newton step. The first passes take full steps (a crack
  // opening usually settles in two or three); after that the step is cut by an exact
  // line search on the energy, which cannot cycle the way full steps of penalty contacts
  // can (one switching on pushes another off): the energy falls at every pass.
  void active_set_passes(const Model& m, Eigen::VectorXd& u, SolveStats& st) {
    st.converged = true;
    for (int pass = 0;; ++pass) {
      double alpha = 1;
      if (pass < kFullSteps) {
        solve_rhs(m, u);
      } else {
        Eigen::VectorXd trial = u;
        solve_rhs(m, trial);
        const Eigen::VectorXd du = trial - u;
        alpha = line_search(m, u, du);
        if (alpha == 1)
          u = trial;
        else
          u += alpha * du;
        ++st.line_searches;
      }
      ++st.iterations;
      std::vector<Column> up, down;
      collect_switches(m, u, up, down);
      if (up.empty() && down.empty() && alpha == 1) break;
      // A cut step can keep flipping a contact whose gap is zero to round-off while the
      // residual is already far below the limit.
      if (alpha < 1 && relative_residual(m, u) < kSettledResidual) break;
      if (pass + 1 >= opt_.max_active_set_passes) {
        spdlog::warn("direct solver: active set not settled after {} passes", pass + 1);
        st.converged = false;
        break;
      }
      st.updates += apply(up, true);
      st.updates += apply(down, false);
    }
  }

  // Exact line search along du: the alpha in (0, 1] where the energy's slope
  //   phi'(alpha) = -r(u + alpha du) . du
  // vanishes. phi' is continuous, increasing and piecewise linear: an affine part (beams,
  // anchors, tethers, loads) plus k s min(0, g0 + alpha s) for every contact and wall term
  // (g the gap, negative when touching; s its rate along du). The affine part comes from
  // the full slope at 0 and 1 minus the penalty terms; the root is found by sweeping the
  // terms' switch points in order.
  double line_search(const Model& m, const Eigen::VectorXd& u, const Eigen::VectorXd& du) const {
    struct Term {
      double k, g0, s;
    };
    std::vector<Term> terms;
    if (m.contacts_enabled)
      for (int b = 0; b < m.bonds(); ++b)
        if (m.state[b] != BondState::kIntact)
          terms.push_back(
              {m.section(b).axial_stiffness(), elongation(m, b, u), elongation(m, b, du)});
    if (m.walls.enabled)
      for (int w = 0; w < 4; ++w) {
        const auto e = Model::wall_normal(w);
        for (std::size_t k = 0; k < m.wall_candidates(w).size(); ++k) {
          // Penetration p = d - gap0 - e.u_i: the gap is -p, its rate e.du_i.
          const int i = m.wall_candidates(w)[k];
          terms.push_back({m.wall_stiffness(), -m.wall_penetration(w, static_cast<int>(k), u),
                           e[0] * du[3 * i] + e[1] * du[3 * i + 1]});
        }
      }
    auto penalty = [&](double a) {
      double c = 0;
      for (const Term& t : terms) c += t.k * t.s * std::min(0.0, t.g0 + a * t.s);
      return c;
    };
    const double d0 = -residual(m, u, nullptr).dot(du);
    if (!(d0 < 0)) return 1;  // not a descent direction: nothing to gain along it
    const Eigen::VectorXd u1 = u + du;
    const double d1 = -residual(m, u1, nullptr).dot(du);
    if (d1 <= 0) return 1;
    const double lin0 = d0 - penalty(0), slope = (d1 - penalty(1)) - lin0;
    // Sweep: A + alpha B is the penalty slope on the current piece.
    double A = 0, B = 0;
    std::vector<std::pair<double, int>> events;
    for (std::size_t i = 0; i < terms.size(); ++i) {
      const Term& t = terms[i];
      const bool on0 = t.g0 < 0 || (t.g0 == 0 && t.s < 0);
      if (on0) {
        A += t.k * t.s * t.g0;
        B += t.k * t.s * t.s;
      }
      if (t.s != 0) {
        const double a = -t.g0 / t.s;
        if (a > 0 && a < 1) events.emplace_back(a, static_cast<int>(i));
      }
    }
    std::sort(events.begin(), events.end());
    double lo = 0;
    for (std::size_t e = 0; e <= events.size(); ++e) {
      const double hi = e < events.size() ? events[e].first : 1.0;
      const double f_hi = lin0 + hi * slope + A + hi * B;
      if (f_hi > 0) {
        const double f_lo = lin0 + lo * slope + A + lo * B;
        const double a = (slope + B) > 0 ? lo - f_lo / (slope + B) : hi;
        return std::clamp(a, lo, hi);
      }
      if (e == events.size()) break;
      const Term& t = terms[events[e].second];
      const double sign = t.s > 0 ? -1.0 : 1.0;  // an opening gap leaves, a closing one joins
      A += sign * t.k * t.s * t.g0;
      B += sign * t.k * t.s * t.s;
      lo = hi;
    }
    return 1;
  }

  void refine(const Model& m, Eigen::VectorXd& u, SolveStats& st) {
    double best = st.residual, checkpoint = st.residual;
    for (int it = 1; it <= kRefineMax; ++it) {
      double load = 0;
      const Eigen::VectorXd r = residual(m, u, &load);
      const double rel = load > 0 ? r.norm() / load : r.norm();
      st.residual = rel;
      if (!std::isfinite(rel) || rel < kResidualLimit) return;
      best = std::min(best, rel);
      // Stalled: less than a halving over the last kRefineWindow iterations.
      if (it % kRefineWindow == 0) {
        if (best > 0.5 * checkpoint) return;
        checkpoint = best;
      }
      Eigen::VectorXd du = solve_vector(r);
      u += du;
      ++st.iterations;
      std::vector<Column> up, down;
      collect_switches(m, u, up, down);
      st.updates += apply(up, true);
      st.updates += apply(down, false);
    }
    st.residual = relative_residual(m, u);
  }

  Eigen::VectorXd solve_vector(const Eigen::VectorXd& b) {
    cholmod_dense* B = cholmod_allocate_dense(n_, 1, n_, CHOLMOD_REAL, &c_);
    double* bx = static_cast<double*>(B->x);
    for (int d = 0; d < n_; ++d) bx[d] = b[d];
    cholmod_dense* X = cholmod_solve(CHOLMOD_A, L_, B, &c_);
    if (!X) throw common::RunError("CHOLMOD solve failed");
    const double* xx = static_cast<const double*>(X->x);
    Eigen::VectorXd x(n_);
    for (int d = 0; d < n_; ++d) x[d] = xx[d];
    cholmod_free_dense(&X, &c_);
    cholmod_free_dense(&B, &c_);
    return x;
  }

  void initial_active_sets(const Model& m, const Eigen::VectorXd& u) {
    model_ = &m;
    n_ = m.dofs();
    beam_E_ = m.params().beam_E;
    shear_ratio_ = m.params().shear_ratio;
    tethers_in_ = m.tethers;
    beam_in_.assign(m.bonds(), 0);
    contact_in_.assign(m.bonds(), 0);
    for (int b = 0; b < m.bonds(); ++b) {
      beam_in_[b] = m.state[b] == BondState::kIntact;
      contact_in_[b] = !beam_in_[b] && m.contacts_enabled && elongation(m, b, u) < 0;
    }
    for (int w = 0; w < 4; ++w) {
      wall_in_[w].assign(m.wall_candidates(w).size(), 0);
      if (!m.walls.enabled) continue;
      for (std::size_t k = 0; k < wall_in_[w].size(); ++k)
        wall_in_[w][k] = m.wall_penetration(w, static_cast<int>(k), u) > 0;
    }
  }

  static double elongation(const Model& m, int b, const Eigen::VectorXd& u) {
    const Bond& bd = m.packing().bonds[b];
    return m.nx(b) * (u[3 * bd.j] - u[3 * bd.i]) + m.ny(b) * (u[3 * bd.j + 1] - u[3 * bd.i + 1]);
  }

  void factorize(const Model& m) {
    using Trip = Eigen::Triplet<double>;
    std::vector<Trip> t;
    t.reserve(static_cast<std::size_t>(m.bonds()) * 21 + m.dofs());
    const auto& bonds = m.packing().bonds;
    auto add_upper = [&](int r, int c, double v) {
      if (r <= c) t.emplace_back(r, c, v);
    };
    for (int b = 0; b < m.bonds(); ++b) {
      const Bond& bd = bonds[b];
      const int idx[6] = {3 * bd.i, 3 * bd.i + 1, 3 * bd.i + 2,
                          3 * bd.j, 3 * bd.j + 1, 3 * bd.j + 2};
      if (beam_in_[b]) {
        const auto k = beam_stiffness(m.nx(b), m.ny(b), m.section(b));
        for (int r = 0; r < 6; ++r)
          for (int c = 0; c < 6; ++c) add_upper(idx[r], idx[c], k[r * 6 + c]);
      } else if (contact_in_[b]) {
        const double kn = m.section(b).axial_stiffness();
        const double g[6] = {-m.nx(b), -m.ny(b), 0, m.nx(b), m.ny(b), 0};
        for (int r = 0; r < 6; ++r)
          for (int c = 0; c < 6; ++c)
            if (g[r] != 0 && g[c] != 0) add_upper(idx[r], idx[c], kn * g[r] * g[c]);
      }
    }
    const double kw = m.wall_stiffness();
    for (int w = 0; w < 4; ++w) {
      const auto e = Model::wall_normal(w);
      const int d = e[0] != 0 ? 0 : 1;
      for (std::size_t k = 0; k < wall_in_[w].size(); ++k)
        if (wall_in_[w][k]) {
          const int dof = 3 * m.wall_candidates(w)[k] + d;
          t.emplace_back(dof, dof, kw);
        }
    }
    for (int d = 0; d < m.dofs(); ++d) t.emplace_back(d, d, m.anchor(d));
    for (const Tether& th : m.tethers) t.emplace_back(th.dof, th.dof, th.stiffness);

    Eigen::SparseMatrix<double, Eigen::ColMajor, int> K(m.dofs(), m.dofs());
    K.setFromTriplets(t.begin(), t.end());
    K.makeCompressed();
    cholmod_sparse* A =
        cholmod_allocate_sparse(K.rows(), K.cols(), K.nonZeros(), 1, 1, 1, CHOLMOD_REAL, &c_);
    std::copy(K.outerIndexPtr(), K.outerIndexPtr() + K.cols() + 1, static_cast<int*>(A->p));
    std::copy(K.innerIndexPtr(), K.innerIndexPtr() + K.nonZeros(), static_cast<int*>(A->i));
    std::copy(K.valuePtr(), K.valuePtr() + K.nonZeros(), static_cast<double*>(A->x));
    if (L_) cholmod_free_factor(&L_, &c_);
    L_ = cholmod_analyze(A, &c_);
    if (!L_) throw common::RunError("CHOLMOD analysis of the stiffness matrix failed");
    cholmod_factorize(A, L_, &c_);
    cholmod_free_sparse(&A, &c_);
    if (c_.status != CHOLMOD_OK || L_->minor < L_->n)
      throw common::RunError("stiffness matrix is not positive definite (CHOLMOD status " +
                             std::to_string(c_.status) + ")");
    // cholmod_updown needs a simplicial LDL' factor.
    if (L_->is_super || L_->is_ll)
      cholmod_change_factor(CHOLMOD_REAL, false, false, false, true, L_, &c_);
    const int* perm = static_cast<const int*>(L_->Perm);
    pinv_.assign(m.dofs(), 0);
    for (int k = 0; k < m.dofs(); ++k) pinv_[perm[k]] = k;
    updates_since_factor_ = 0;
  }

  void append_beam_columns(const Model& m, int b, std::vector<Column>& cols) const {
    const Bond& bd = m.packing().bonds[b];
    const int idx[6] = {3 * bd.i, 3 * bd.i + 1, 3 * bd.i + 2, 3 * bd.j, 3 * bd.j + 1, 3 * bd.j + 2};
    const auto w = beam_stiffness_factor(m.nx(b), m.ny(b), m.section(b));
    for (int c = 0; c < 3; ++c) {
      Column col;
      for (int r = 0; r < 6; ++r) col.add(idx[r], w[c * 6 + r]);
      cols.push_back(col);
    }
  }

  void append_contact_column(const Model& m, int b, std::vector<Column>& cols) const {
    const Bond& bd = m.packing().bonds[b];
    const double s = std::sqrt(m.section(b).axial_stiffness());
    Column col;
    col.add(3 * bd.i, -s * m.nx(b));
    col.add(3 * bd.i + 1, -s * m.ny(b));
    col.add(3 * bd.j, s * m.nx(b));
    col.add(3 * bd.j + 1, s * m.ny(b));
    cols.push_back(col);
  }

  void append_wall_column(const Model& m, int w, int k, std::vector<Column>& cols) const {
    const auto e = Model::wall_normal(w);
    Column col;
    col.add(3 * m.wall_candidates(w)[k] + (e[0] != 0 ? 0 : 1), std::sqrt(m.wall_stiffness()));
    cols.push_back(col);
  }

  static constexpr int kFullSteps = 8;
  static constexpr double kResidualLimit = 1e-6, kSettledResidual = 1e-10;
  static constexpr int kRefineMax = 200, kRefineWindow = 10;

  void collect_switches(const Model& m, const Eigen::VectorXd& u, std::vector<Column>& up,
                        std::vector<Column>& down) {
    if (m.contacts_enabled)
      for (int b = 0; b < m.bonds(); ++b) {
        if (m.state[b] == BondState::kIntact) continue;
        const bool want = elongation(m, b, u) < 0;
        if (want != static_cast<bool>(contact_in_[b])) {
          append_contact_column(m, b, want ? up : down);
          contact_in_[b] = want;
        }
      }
    for (int w = 0; w < 4; ++w)
      for (std::size_t k = 0; k < wall_in_[w].size(); ++k) {
        const bool want = m.walls.enabled && m.wall_penetration(w, static_cast<int>(k), u) > 0;
        if (want != static_cast<bool>(wall_in_[w][k])) {
          append_wall_column(m, w, static_cast<int>(k), want ? up : down);
          wall_in_[w][k] = want;
        }
      }
  }

  long apply(const std::vector<Column>& cols, bool update) {
    if (cols.empty()) return 0;
    const std::size_t n = static_cast<std::size_t>(n_);
    std::size_t nnz = 0;
    for (const auto& c : cols) nnz += c.nnz;
    cholmod_sparse* C = cholmod_allocate_sparse(n, cols.size(), nnz, 1, 1, 0, CHOLMOD_REAL, &c_);
    int* cp = static_cast<int*>(C->p);
    int* ci = static_cast<int*>(C->i);
    double* cx = static_cast<double*>(C->x);
    std::size_t pos = 0;
    for (std::size_t j = 0; j < cols.size(); ++j) {
      cp[j] = static_cast<int>(pos);
      std::array<std::pair<int, double>, 6> e;
      const int q = cols[j].nnz;
      for (int k = 0; k < q; ++k) e[k] = {pinv_[cols[j].row[k]], cols[j].val[k]};
      for (int a = 1; a < q; ++a)  // insertion sort of at most 6 entries
        for (int k = a; k > 0 && e[k].first < e[k - 1].first; --k) std::swap(e[k], e[k - 1]);
      for (int k = 0; k < q; ++k) {
        ci[pos] = e[k].first;
        cx[pos] = e[k].second;
        ++pos;
      }
    }
    cp[cols.size()] = static_cast<int>(pos);
    const int ok = cholmod_updown(update, C, L_, &c_);
    cholmod_free_sparse(&C, &c_);
    if (!ok || c_.status != CHOLMOD_OK)
      throw common::RunError("CHOLMOD update of the stiffness factor failed (status " +
                             std::to_string(c_.status) + ")");
    updates_since_factor_ += static_cast<long>(cols.size());
    return static_cast<long>(cols.size());
  }

  void solve_rhs(const Model& m, Eigen::VectorXd& u) {
    cholmod_dense* B = cholmod_allocate_dense(n_, 1, n_, CHOLMOD_REAL, &c_);
    double* bx = static_cast<double*>(B->x);
    for (int d = 0; d < n_; ++d) bx[d] = m.f_ext[d];
    for (const Tether& th : m.tethers) bx[th.dof] += th.stiffness * th.target;
    if (m.walls.enabled) {
      const double kw = m.wall_stiffness();
      for (int w = 0; w < 4; ++w) {
        const auto e = Model::wall_normal(w);
        const int d = e[0] != 0 ? 0 : 1;
        const double sign = e[0] + e[1];
        for (std::size_t k = 0; k < wall_in_[w].size(); ++k)
          if (wall_in_[w][k])
            bx[3 * m.wall_candidates(w)[k] + d] +=
                kw * sign * (m.walls.displacement[w] - m.wall_gap0(w, static_cast<int>(k)));
      }
    }
    cholmod_dense* X = cholmod_solve(CHOLMOD_A, L_, B, &c_);
    if (!X) throw common::RunError("CHOLMOD solve failed");
    const double* xx = static_cast<const double*>(X->x);
    for (int d = 0; d < n_; ++d) u[d] = xx[d];
    cholmod_free_dense(&X, &c_);
    cholmod_free_dense(&B, &c_);
  }

  DirectOptions opt_;
  cholmod_common c_;
  cholmod_factor* L_ = nullptr;
  const Model* model_ = nullptr;
  int n_ = 0;
  double beam_E_ = 0, shear_ratio_ = 0;
  std::vector<Tether> tethers_in_;  // the tethers in the factor
  long updates_since_factor_ = 0;
  std::vector<int> pinv_;
  std::vector<char> beam_in_, contact_in_;
  std::array<std::vector<char>, 4> wall_in_;
};

}  // namespace

std::unique_ptr<MechanicsSolver> make_direct_solver(const DirectOptions& o) {
  return std::make_unique<DirectSolver>(o);
}

}  // namespace fracsim
