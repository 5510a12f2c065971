#include "fracsim/calibration.hpp"

#include <cmath>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "common/error.hpp"

namespace fracsim {

BiaxialResult biaxial_test(const Packing& p, const MechParams& params, double strain,
                           double interior_fraction, int axis) {
  Model m(p, params);
  const Box b = m.container();
  if (axis == 0)
    m.walls.displacement = {strain * b.width / 2, strain * b.width / 2, 0.0, 0.0};
  else
    m.walls.displacement = {0.0, 0.0, strain * b.height / 2, strain * b.height / 2};
  Eigen::VectorXd u;
  auto solver = make_direct_solver();
  const SolveStats st = solver->solve(m, u);
  BiaxialResult r;
  r.residual = st.residual;

  // Affine fit u = c + G X over interior particles (least squares, normal equations).
  const double cx = b.x0 + b.width / 2, cy = b.y0 + b.height / 2;
  const double hx = interior_fraction * b.width / 2, hy = interior_fraction * b.height / 2;
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d bx = Eigen::Vector3d::Zero(), by = Eigen::Vector3d::Zero();
  int used = 0;
  for (int i = 0; i < m.particles(); ++i) {
    const double dx = p.x[i] - cx, dy = p.y[i] - cy;
    if (std::abs(dx) > hx || std::abs(dy) > hy) continue;
    const Eigen::Vector3d row(1.0, dx, dy);
    A += row * row.transpose();
    bx += row * u[3 * i];
    by += row * u[3 * i + 1];
    ++used;
  }
  if (used < 10) throw common::RunError("biaxial test: too few interior particles");
  const Eigen::Vector3d gx = A.ldlt().solve(bx), gy = A.ldlt().solve(by);
  r.exx = gx[1];
  r.eyy = gy[2];
  const auto f = wall_forces(m, u);
  r.sxx = -0.5 * (f[kLeft] + f[kRight]) / b.height;
  r.syy = -0.5 * (f[kBottom] + f[kTop]) / b.width;
  // Isotropic in-plane law: E' exx = sxx - nu' syy, E' eyy = syy - nu' sxx.
  Eigen::Matrix2d M;
  M << r.exx, r.syy, r.eyy, r.sxx;
  const Eigen::Vector2d sol = M.fullPivLu().solve(Eigen::Vector2d(r.sxx, r.syy));
  r.plane_strain_modulus = sol[0];
  r.nu_inplane = sol[1];
  r.poisson_ratio = r.nu_inplane / (1.0 + r.nu_inplane);
  return r;
}

Calibration calibrate(const Packing& p, MechParams base, double target_modulus, double target_nu,
                      bool match_poisson, double strain, double min_shear_ratio,
                      double max_shear_ratio) {
  Calibration c;
  c.target_modulus = target_modulus;
  c.target_poisson = target_nu;
  base.beam_E = 1.0;  // the response is linear in the beam modulus: calibrate at 1, scale
  auto run = [&](double ratio) {
    MechParams q = base;
    q.shear_ratio = ratio;
    ++c.tests;
    return biaxial_test(p, q, strain);
  };
  BiaxialResult at = run(base.shear_ratio);
  if (match_poisson) {
    const double want = target_nu / (1.0 - target_nu);  // in-plane ratio the lattice needs
    BiaxialResult lo = run(min_shear_ratio);            // softest shear: largest nu'
    if (lo.nu_inplane < want) {
      c.poisson_reachable = false;
      base.shear_ratio = min_shear_ratio;
      at = lo;
    } else {
      // nu' falls as the shear ratio grows: bisect in log(ratio).
      double a = std::log(min_shear_ratio), bnd = std::log(max_shear_ratio);
      BiaxialResult hi = run(max_shear_ratio);
      if (hi.nu_inplane > want) {
        base.shear_ratio = max_shear_ratio;
        at = hi;
      } else {
        // Illinois (regula falsi) on log(ratio): nu' varies smoothly, few tests needed.
        double fa = lo.nu_inplane - want, fb = hi.nu_inplane - want;
        int side = 0;
        for (int it = 0; it < 20; ++it) {
          const double mid = (a * fb - bnd * fa) / (fb - fa);
          at = run(std::exp(mid));
          base.shear_ratio = std::exp(mid);
          const double fm = at.nu_inplane - want;
          if (std::abs(fm) < 0.002 * want) break;
          if ((fm > 0) == (fa > 0)) {
            a = mid;
            fa = fm;
            if (side == -1) fb /= 2;
            side = -1;
          } else {
            bnd = mid;
            fb = fm;
            if (side == 1) fa /= 2;
            side = 1;
          }
        }
      }
    }
  }
  const double scale = target_modulus / at.plane_strain_modulus;
  base.beam_E = scale;
  c.params = base;
  c.measured = at;
  c.measured.plane_strain_modulus *= scale;
  c.measured.sxx *= scale;
  c.measured.syy *= scale;
  c.note = fmt::format(
      "calibrated E' = {:.4g} Pa (beam E = {:.4g} Pa, shear ratio G/E = {:.3g}); lattice "
      "Poisson ratio (plane strain) {:.3f}, target {:.3f}{}",
      c.measured.plane_strain_modulus, scale, base.shear_ratio, at.poisson_ratio, target_nu,
      c.poisson_reachable || !match_poisson
          ? ""
          : " is out of reach: a 2D pair lattice cannot exceed nu' = 1/3 (plane-strain nu = "
            "1/4), so the softest shear ratio is used; E' (what fracture opening depends on) "
            "is matched exactly");
  return c;
}

}  // namespace fracsim
