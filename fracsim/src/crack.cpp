#include "fracsim/crack.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

namespace fracsim {

double Crack::tx() const {
  return std::cos(angle);
}
double Crack::ty() const {
  return std::sin(angle);
}

std::vector<CrackCut> cut_bonds(const Packing& p, const Crack& c) {
  const double tx = c.tx(), ty = c.ty(), nx = -ty, ny = tx;
  std::vector<CrackCut> cuts;
  for (std::size_t b = 0; b < p.bonds.size(); ++b) {
    const Bond& bd = p.bonds[b];
    // Signed distances of both centres from the crack line.
    const double di = (p.x[bd.i] - c.cx) * nx + (p.y[bd.i] - c.cy) * ny;
    const double dj = (p.x[bd.j] - c.cx) * nx + (p.y[bd.j] - c.cy) * ny;
    if ((di > 0) == (dj > 0) || di == dj) continue;
    const double f = di / (di - dj);
    const double xs = p.x[bd.i] + f * (p.x[bd.j] - p.x[bd.i]);
    const double ys = p.y[bd.i] + f * (p.y[bd.j] - p.y[bd.i]);
    const double s = (xs - c.cx) * tx + (ys - c.cy) * ty;
    if (std::abs(s) > c.half_length) continue;
    CrackCut cut;
    cut.bond = static_cast<int>(b);
    cut.s = s;
    cut.plus = di > 0 ? bd.i : bd.j;
    cut.minus = di > 0 ? bd.j : bd.i;
    cuts.push_back(cut);
  }
  std::sort(cuts.begin(), cuts.end(), [](const CrackCut& a, const CrackCut& b) {
    return a.s < b.s || (a.s == b.s && a.bond < b.bond);
  });
  // Tributary lengths: the crack is split at midpoints between consecutive crossings.
  for (std::size_t k = 0; k < cuts.size(); ++k) {
    const double lo = k == 0 ? -c.half_length : 0.5 * (cuts[k - 1].s + cuts[k].s);
    const double hi = k + 1 == cuts.size() ? c.half_length : 0.5 * (cuts[k].s + cuts[k + 1].s);
    cuts[k].tributary = hi - lo;
  }
  return cuts;
}

void open_crack(Model& m, const std::vector<CrackCut>& cuts) {
  for (const CrackCut& cut : cuts) {
    m.state[cut.bond] = BondState::kNatural;
    m.break_time[cut.bond] = 0.0;
    m.break_mode[cut.bond] = 2;
  }
  if (!cuts.empty()) m.contacts_enabled = true;
}

void add_crack_pressure(Model& m, const Crack& c, const std::vector<CrackCut>& cuts,
                        double pressure) {
  const double nx = -c.ty(), ny = c.tx();
  for (const CrackCut& cut : cuts) {
    const double f = pressure * cut.tributary;  // N per unit thickness
    m.f_ext[3 * cut.plus] += f * nx;
    m.f_ext[3 * cut.plus + 1] += f * ny;
    m.f_ext[3 * cut.minus] -= f * nx;
    m.f_ext[3 * cut.minus + 1] -= f * ny;
  }
}

std::vector<double> crack_opening(const Model& m, const Crack& c, const std::vector<CrackCut>& cuts,
                                  const Eigen::VectorXd& u) {
  (void)m;
  const double nx = -c.ty(), ny = c.tx();
  std::vector<double> w;
  w.reserve(cuts.size());
  for (const CrackCut& cut : cuts)
    w.push_back(nx * (u[3 * cut.plus] - u[3 * cut.minus]) +
                ny * (u[3 * cut.plus + 1] - u[3 * cut.minus + 1]));
  return w;
}

std::array<double, 2> sneddon_displacement(const Crack& c, double plane_strain_modulus, double nu,
                                           double x, double y) {
  using cd = std::complex<double>;
  // Crack frame: origin at the centre, x' along the crack.
  const double dx = x - c.cx, dy = y - c.cy;
  const double xl = dx * c.tx() + dy * c.ty(), yl = -dx * c.ty() + dy * c.tx();
  const double E = plane_strain_modulus * (1 - nu * nu), mu = E / (2 * (1 + nu));
  const double kappa = 3 - 4 * nu, a = c.half_length, p = c.pressure;
  const cd z(xl, yl);
  // sqrt(z - a) sqrt(z + a): branch cut on [-a, a], ~z at infinity.
  const cd root = std::sqrt(z - a) * std::sqrt(z + a);
  const cd Z = p * (z / root - 1.0);
  const cd Zbar = p * (root - z);  // integral of Z
  const double ux = ((kappa - 1) / 2 * Zbar.real() - yl * Z.imag()) / (2 * mu);
  const double uy = ((kappa + 1) / 2 * Zbar.imag() - yl * Z.real()) / (2 * mu);
  return {ux * c.tx() - uy * c.ty(), ux * c.ty() + uy * c.tx()};
}

void prescribe_sneddon_far_field(Model& m, const Crack& c, double plane_strain_modulus, double nu) {
  m.walls.enabled = false;
  const Packing& p = m.packing();
  std::vector<char> done(m.particles(), 0);
  for (int w = 0; w < 4; ++w)
    for (int i : m.wall_candidates(w)) {
      if (done[i]) continue;
      done[i] = 1;
      const auto u = sneddon_displacement(c, plane_strain_modulus, nu, p.x[i], p.y[i]);
      m.tethers.push_back({3 * i, u[0], 100 * m.mean_kn()});
      m.tethers.push_back({3 * i + 1, u[1], 100 * m.mean_kn()});
    }
}

}  // namespace fracsim
