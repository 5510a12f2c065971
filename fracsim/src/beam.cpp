#include "fracsim/beam.hpp"

#include <algorithm>
#include <cmath>

namespace fracsim {
namespace {
// Rows of the strain-displacement map B (3 x 6): elongation, phi_i, phi_j.
struct BRows {
  Dofs6 delta, phi_i, phi_j;
};
BRows b_rows(double nx, double ny, double length) {
  const double sx = -ny, sy = nx;  // s = n rotated by +90 degrees
  BRows b;
  b.delta = {-nx, -ny, 0.0, nx, ny, 0.0};
  // chord rotation psi = s . (u_j - u_i) / L; phi = theta - psi
  b.phi_i = {sx / length, sy / length, 1.0, -sx / length, -sy / length, 0.0};
  b.phi_j = {sx / length, sy / length, 0.0, -sx / length, -sy / length, 1.0};
  return b;
}
double dot6(const Dofs6& a, const Dofs6& b) {
  double s = 0;
  for (int k = 0; k < 6; ++k) s += a[k] * b[k];
  return s;
}
}  // namespace

BeamDeformation beam_deformation(double nx, double ny, double length, const Dofs6& u) {
  const BRows b = b_rows(nx, ny, length);
  return {dot6(b.delta, u), dot6(b.phi_i, u), dot6(b.phi_j, u)};
}

BeamForces beam_forces(double nx, double ny, const BeamSection& s, const Dofs6& u) {
  const BRows b = b_rows(nx, ny, s.length);
  const BeamDeformation d{dot6(b.delta, u), dot6(b.phi_i, u), dot6(b.phi_j, u)};
  const double kn = s.axial_stiffness(), c = s.bending_coefficient(), phi = s.phi();
  BeamForces f;
  f.axial = kn * d.elongation;
  // Timoshenko end moments (seed eq. 2.16 in end-moment form).
  f.moment_i = c * ((4.0 + phi) * d.phi_i + (2.0 - phi) * d.phi_j);
  f.moment_j = c * ((2.0 - phi) * d.phi_i + (4.0 + phi) * d.phi_j);
  f.shear = (f.moment_i + f.moment_j) / s.length;
  for (int k = 0; k < 6; ++k)
    f.dof[k] = f.axial * b.delta[k] + f.moment_i * b.phi_i[k] + f.moment_j * b.phi_j[k];
  f.energy = 0.5 * (f.axial * d.elongation + f.moment_i * d.phi_i + f.moment_j * d.phi_j);
  return f;
}

std::array<double, 36> beam_stiffness(double nx, double ny, const BeamSection& s) {
  const auto w = beam_stiffness_factor(nx, ny, s);
  std::array<double, 36> k{};
  for (int r = 0; r < 6; ++r)
    for (int q = 0; q < 6; ++q) {
      double v = 0;
      for (int c = 0; c < 3; ++c) v += w[c * 6 + r] * w[c * 6 + q];
      k[r * 6 + q] = v;
    }
  return k;
}

std::array<double, 18> beam_stiffness_factor(double nx, double ny, const BeamSection& s) {
  const BRows b = b_rows(nx, ny, s.length);
  const double kn = s.axial_stiffness(), c = s.bending_coefficient(), phi = s.phi();
  // D = diag(kn) + c [[4+Phi, 2-Phi], [2-Phi, 4+Phi]]; the 2x2 block has eigenvectors
  // (1, 1)/sqrt2 with eigenvalue 6c and (1, -1)/sqrt2 with eigenvalue (2 + 2 Phi) c.
  const double a0 = std::sqrt(kn);
  const double a1 = std::sqrt(6.0 * c / 2.0);
  const double a2 = std::sqrt((2.0 + 2.0 * phi) * c / 2.0);
  std::array<double, 18> w{};
  for (int r = 0; r < 6; ++r) {
    w[0 * 6 + r] = a0 * b.delta[r];
    w[1 * 6 + r] = a1 * (b.phi_i[r] + b.phi_j[r]);
    w[2 * 6 + r] = a2 * (b.phi_i[r] - b.phi_j[r]);
  }
  return w;
}

FailureIndex failure_index(const BeamDeformation& d, double length0, double eps_c, double phi_c) {
  FailureIndex f;
  // seed eq. 2.52, tension only: every bond is compressed by the in-situ stress and
  // counting compression would break the whole rock (DESIGN 3.3).
  const double eps = std::max(d.elongation / length0, 0.0);
  f.strain_term = (eps / eps_c) * (eps / eps_c);
  f.rotation_term = std::max(std::abs(d.phi_i), std::abs(d.phi_j)) / phi_c;
  f.tau = f.strain_term + f.rotation_term;
  return f;
}

Dofs6 contact_forces(double nx, double ny, double stiffness, const Dofs6& u) {
  const double delta = nx * (u[3] - u[0]) + ny * (u[4] - u[1]);
  Dofs6 f{};
  if (delta >= 0) return f;
  const double n = stiffness * delta;  // compressive: negative
  f[0] = -n * nx;
  f[1] = -n * ny;
  f[3] = n * nx;
  f[4] = n * ny;
  return f;
}

}  // namespace fracsim
