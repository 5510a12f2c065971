#include "fracsim/mechanics.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace fracsim {

Model::Model(const Packing& packing, const MechParams& params)
    : packing_(&packing), params_(params) {
  const int nb = static_cast<int>(packing.bonds.size());
  nx_.resize(nb);
  ny_.resize(nb);
  sections_.resize(nb);
  for (int b = 0; b < nb; ++b) {
    const Bond& bd = packing.bonds[b];
    const double dx = packing.x[bd.j] - packing.x[bd.i], dy = packing.y[bd.j] - packing.y[bd.i];
    const double len = std::hypot(dx, dy);
    if (!(len > 0)) throw std::invalid_argument("bond between coincident particles");
    nx_[b] = dx / len;
    ny_[b] = dy / len;
  }
  state.assign(nb, BondState::kIntact);
  break_time.assign(nb, -1.0);
  break_mode.assign(nb, -1);
  f_ext = Eigen::VectorXd::Zero(3 * packing.size());
  set_beam_modulus(params.beam_E);

  // Default container: the bounding box of the discs.
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (std::size_t i = 0; i < packing.size(); ++i) {
    x0 = std::min(x0, packing.x[i] - packing.r[i]);
    x1 = std::max(x1, packing.x[i] + packing.r[i]);
    y0 = std::min(y0, packing.y[i] - packing.r[i]);
    y1 = std::max(y1, packing.y[i] + packing.r[i]);
  }
  set_container(Box{x0, y0, x1 - x0, y1 - y0});
}

void Model::set_beam_modulus(double E) {
  params_.beam_E = E;
  const Packing& p = *packing_;
  double sum = 0;
  for (std::size_t b = 0; b < sections_.size(); ++b) {
    const Bond& bd = p.bonds[b];
    BeamSection& s = sections_[b];
    s.length = bd.length0;
    s.width = params_.width_factor * (p.r[bd.i] + p.r[bd.j]);
    s.E = E;
    s.G = E * params_.shear_ratio;
    sum += s.axial_stiffness();
  }
  mean_kn_ = sections_.empty() ? E : sum / sections_.size();
}

void Model::set_shear_ratio(double ratio) {
  params_.shear_ratio = ratio;
  set_beam_modulus(params_.beam_E);
}

void Model::set_container(const Box& box) {
  box_ = box;
  const Packing& p = *packing_;
  double rmax = 0, rmin = 1e300;
  for (double r : p.r) {
    rmax = std::max(rmax, r);
    rmin = std::min(rmin, r);
  }
  for (int w = 0; w < 4; ++w) {
    wall_cand_[w].clear();
    wall_gap0_[w].clear();
  }
  for (int i = 0; i < particles(); ++i) {
    const double gaps[4] = {p.x[i] - p.r[i] - box.x0, box.x1() - (p.x[i] + p.r[i]),
                            p.y[i] - p.r[i] - box.y0, box.y1() - (p.y[i] + p.r[i])};
    for (int w = 0; w < 4; ++w)
      if (gaps[w] < rmax) {
        wall_cand_[w].push_back(i);
        // The walls stand for the confining rock, cast against the first particle layer:
        // a disc whose gap to the wall is below r_min has no room for another disc
        // behind it, so it touches the wall force-free at the start (seed 2.4.1.3: after
        // relaxation the wall forces are zero). Without this, random gaps let the walls
        // load only a handful of discs and the applied strain mostly closes gaps.
        // Displacements are small against r_max, so no other particle can reach a wall.
        // (The 1e-9 lets a gap of exactly r_min, as the row ends of a hexagonal layout have,
        // count whatever its round-off.)
        wall_gap0_[w].push_back(gaps[w] < rmin * (1 + 1e-9) ? 0.0 : gaps[w]);
      }
  }
}

double Model::anchor(int dof) const {
  const double k = params_.anchor_factor * mean_kn_;
  if (dof % 3 != 2) return k;
  const double r = packing_->r[dof / 3];
  return k * r * r;
}

Dofs6 Model::bond_dofs(int b, const Eigen::VectorXd& u) const {
  const Bond& bd = packing_->bonds[b];
  return {u[3 * bd.i], u[3 * bd.i + 1], u[3 * bd.i + 2],
          u[3 * bd.j], u[3 * bd.j + 1], u[3 * bd.j + 2]};
}

std::array<double, 2> Model::wall_normal(int w) {
  switch (w) {
    case kLeft:
      return {1, 0};
    case kRight:
      return {-1, 0};
    case kBottom:
      return {0, 1};
    default:
      return {0, -1};
  }
}

double Model::wall_penetration(int w, int k, const Eigen::VectorXd& u) const {
  const int i = wall_cand_[w][k];
  const auto e = wall_normal(w);
  return walls.displacement[w] - wall_gap0_[w][k] - (e[0] * u[3 * i] + e[1] * u[3 * i + 1]);
}

Eigen::VectorXd residual(const Model& m, const Eigen::VectorXd& u, double* load_norm) {
  Eigen::VectorXd r = m.f_ext;
  Eigen::VectorXd wall = Eigen::VectorXd::Zero(m.dofs());
  const auto& bonds = m.packing().bonds;
  for (int b = 0; b < m.bonds(); ++b) {
    const Bond& bd = bonds[b];
    const Dofs6 ub = m.bond_dofs(b, u);
    Dofs6 f{};
    if (m.state[b] == BondState::kIntact) {
      f = beam_forces(m.nx(b), m.ny(b), m.section(b), ub).dof;
    } else if (m.contacts_enabled) {
      f = contact_forces(m.nx(b), m.ny(b), m.section(b).axial_stiffness(), ub);
    } else {
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      r[3 * bd.i + k] -= f[k];
      r[3 * bd.j + k] -= f[3 + k];
    }
  }
  if (m.walls.enabled) {
    const double kw = m.wall_stiffness();
    for (int w = 0; w < 4; ++w) {
      const auto e = Model::wall_normal(w);
      for (std::size_t k = 0; k < m.wall_candidates(w).size(); ++k) {
        const double pen = m.wall_penetration(w, static_cast<int>(k), u);
        if (pen <= 0) continue;
        const int i = m.wall_candidates(w)[k];
        wall[3 * i] += kw * pen * e[0];
        wall[3 * i + 1] += kw * pen * e[1];
      }
    }
  }
  for (int d = 0; d < m.dofs(); ++d) r[d] += wall[d] - m.anchor(d) * u[d];
  for (const Tether& t : m.tethers) {
    const double f = t.stiffness * (t.target - u[t.dof]);
    r[t.dof] += f;
    wall[t.dof] += f;  // counts as an applied load for the relative residual
  }
  if (load_norm) *load_norm = m.f_ext.norm() + wall.norm();
  return r;
}

std::vector<double> particle_mean_stress(const Model& m, const Eigen::VectorXd& u) {
  const Packing& p = m.packing();
  std::vector<double> trace(p.size(), 0.0);
  for (int b = 0; b < m.bonds(); ++b) {
    const Bond& bd = p.bonds[b];
    const Dofs6 ub = m.bond_dofs(b, u);
    Dofs6 f{};
    if (m.state[b] == BondState::kIntact) {
      f = beam_forces(m.nx(b), m.ny(b), m.section(b), ub).dof;
    } else if (m.contacts_enabled) {
      f = contact_forces(m.nx(b), m.ny(b), m.section(b).axial_stiffness(), ub);
    } else {
      continue;
    }
    // The bond acts on i with -f[0..1] at x_c = r_i n, on j with -f[3..4] at x_c = -r_j n.
    const double nx = m.nx(b), ny = m.ny(b);
    trace[bd.i] += -p.r[bd.i] * (nx * f[0] + ny * f[1]);
    trace[bd.j] += p.r[bd.j] * (nx * f[3] + ny * f[4]);
  }
  const double solid = 1.0 - p.porosity;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double area = M_PI * p.r[i] * p.r[i] / (solid > 0 ? solid : 1.0);
    trace[i] = 0.5 * trace[i] / area;
  }
  return trace;
}

double relative_residual(const Model& m, const Eigen::VectorXd& u) {
  double load = 0;
  const Eigen::VectorXd r = residual(m, u, &load);
  return load > 0 ? r.norm() / load : r.norm();
}

std::array<double, 4> wall_forces(const Model& m, const Eigen::VectorXd& u) {
  std::array<double, 4> f{0, 0, 0, 0};
  if (!m.walls.enabled) return f;
  const double kw = m.wall_stiffness();
  for (int w = 0; w < 4; ++w)
    for (std::size_t k = 0; k < m.wall_candidates(w).size(); ++k)
      f[w] += kw * std::max(0.0, m.wall_penetration(w, static_cast<int>(k), u));
  return f;
}

Dofs6 Model::failure_dofs(int b, const Eigen::VectorXd& u) const {
  Dofs6 d = bond_dofs(b, u);
  if (failure_reference.size() == u.size()) {
    const Dofs6 r = bond_dofs(b, failure_reference);
    for (int k = 0; k < 6; ++k) d[k] -= r[k];
  }
  return d;
}

std::vector<double> failure_indices(const Model& m, const Eigen::VectorXd& u) {
  std::vector<double> tau(m.bonds(), 0.0);
  const auto& bonds = m.packing().bonds;
  for (int b = 0; b < m.bonds(); ++b) {
    if (m.state[b] != BondState::kIntact) continue;
    const BeamDeformation d =
        beam_deformation(m.nx(b), m.ny(b), m.section(b).length, m.failure_dofs(b, u));
    tau[b] = failure_index(d, bonds[b].length0, bonds[b].eps_c, bonds[b].phi_c).tau;
  }
  return tau;
}

BreakStats equilibrate_and_break(Model& m, MechanicsSolver& solver, Eigen::VectorXd& u, double time,
                                 const BreakOptions& o, std::vector<Event>& events) {
  BreakStats st;
  const auto& p = m.packing();
  for (;;) {
    st.last = solver.solve(m, u);
    ++st.solves;
    std::vector<double> tau = failure_indices(m, u);
    if (tau.empty()) break;
    const int k = std::max(1, o.bonds_per_solve);
    // Largest first; ties broken by index so the order is deterministic.
    auto worse = [&](int a, int b) { return tau[a] > tau[b] || (tau[a] == tau[b] && a < b); };
    int w = 0;  // the worst bond
    for (int b = 1; b < static_cast<int>(tau.size()); ++b)
      if (worse(b, w)) w = b;
    std::vector<int> order{w};
    if (k > 1 && tau[w] > 1.0) {
      order.clear();
      // The bonds over the limit, worst first, each kept unless it lies near one already
      // taken for this batch (BreakOptions::batch_separation).
      std::vector<int> over;
      for (int b = 0; b < static_cast<int>(tau.size()); ++b)
        if (tau[b] > 1.0) over.push_back(b);
      std::sort(over.begin(), over.end(), worse);
      for (int b : over) {
        if (static_cast<int>(order.size()) >= k) break;
        const Bond& bb = p.bonds[b];
        const double bx = 0.5 * (p.x[bb.i] + p.x[bb.j]), by = 0.5 * (p.y[bb.i] + p.y[bb.j]);
        bool near = false;
        for (int a : order) {
          const Bond& ba = p.bonds[a];
          const double ax = 0.5 * (p.x[ba.i] + p.x[ba.j]), ay = 0.5 * (p.y[ba.i] + p.y[ba.j]);
          const double d = o.batch_separation * 0.5 * (ba.length0 + bb.length0);
          if ((ax - bx) * (ax - bx) + (ay - by) * (ay - by) < d * d) {
            near = true;
            break;
          }
        }
        if (!near) order.push_back(b);
      }
    }
    st.max_tau = tau[w];
    if (st.max_tau <= 1.0) break;
    if (st.breaks >= o.max_breaks) {
      st.hit_limit = true;
      break;
    }
    if (o.should_stop && o.should_stop()) {
      st.stopped = true;
      break;
    }
    for (int b : order) {
      if (tau[b] <= 1.0) break;
      const Bond& bd = p.bonds[b];
      const Dofs6 ub = m.bond_dofs(b, u);
      const BeamDeformation d =
          beam_deformation(m.nx(b), m.ny(b), m.section(b).length, m.failure_dofs(b, u));
      const FailureIndex fi = failure_index(d, bd.length0, bd.eps_c, bd.phi_c);
      Event ev;
      ev.time = time;
      ev.bond = b;
      ev.mode = fi.tensile() ? 0 : 1;
      ev.tau = fi.tau;
      ev.energy = beam_forces(m.nx(b), m.ny(b), m.section(b), ub).energy;
      // Event location: the contact point on the bond, displaced.
      const double wi = p.r[bd.i] / (p.r[bd.i] + p.r[bd.j]);
      ev.x = p.x[bd.i] + wi * (p.x[bd.j] - p.x[bd.i]) + 0.5 * (ub[0] + ub[3]);
      ev.y = p.y[bd.i] + wi * (p.y[bd.j] - p.y[bd.i]) + 0.5 * (ub[1] + ub[4]);
      events.push_back(ev);
      m.state[b] = BondState::kBroken;
      m.break_time[b] = time;
      m.break_mode[b] = static_cast<std::int8_t>(ev.mode);
      m.contacts_enabled = true;
      ++st.breaks;
    }
    if (o.after_breaks) o.after_breaks();
  }
  return st;
}

}  // namespace fracsim
