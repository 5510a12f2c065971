#pragma once
// Pure force laws of the bonded-disc model, linearised about the reference configuration
// (small displacements). Unit-tested without a simulator (tests/fracsim/unit_kernels.cpp).
#include <array>

namespace fracsim {

// Geometry and stiffness of one 2D Timoshenko beam between two disc centres, per unit
// out-of-plane thickness (seed eqs. 2.4-2.6, 2.16-2.17): cross-section A = w (w = beam
// width), I = w^3 / 12, Phi = 12 E I / (G A L^2).
struct BeamSection {
  double length = 1;  // L, stress-free length (installed centre distance)
  double width = 1;   // w
  double E = 1;       // beam Young's modulus
  double G = 1;       // beam shear modulus
  double axial_stiffness() const { return E * width / length; }  // kn = E A / L
  double phi() const {
    return 12.0 * E * (width * width * width / 12.0) / (G * width * length * length);
  }
  // Bending coefficient c = E I / (L (1 + Phi)) of the end-moment relations.
  double bending_coefficient() const {
    return E * (width * width * width / 12.0) / (length * (1.0 + phi()));
  }
};

// Local deformation of a bond from the six dofs (u_ix, u_iy, theta_i, u_jx, u_jy, theta_j).
// n = unit vector from i to j in the reference configuration.
struct BeamDeformation {
  double elongation = 0;  // delta = n . (u_j - u_i)
  double phi_i = 0;       // theta_i - chord rotation (seed phi_ij)
  double phi_j = 0;       // theta_j - chord rotation (seed phi_ji)
};

struct BeamForces {
  double axial = 0;     // N, tension positive
  double shear = 0;     // V = (M_i + M_j) / L
  double moment_i = 0;  // end moments, counter-clockwise positive
  double moment_j = 0;
  // Internal-force vector K_b u_b on the six dofs; the beam acts on the particles with
  // minus this (equilibrium: sum of K u = external forces).
  std::array<double, 6> dof{};
  double energy = 0;  // stored elastic energy, 1/2 u_b^T K_b u_b
};

using Dofs6 = std::array<double, 6>;

BeamDeformation beam_deformation(double nx, double ny, double length, const Dofs6& u);
// Internal force vector and end quantities for the bond's deformation.
BeamForces beam_forces(double nx, double ny, const BeamSection& s, const Dofs6& u);
// The 6x6 element stiffness K_b (row-major), symmetric positive semi-definite of rank 3.
std::array<double, 36> beam_stiffness(double nx, double ny, const BeamSection& s);
// K_b = W W^T with W 6x3 (column-major: W[c * 6 + r]); used for rank-3 downdates.
std::array<double, 18> beam_stiffness_factor(double nx, double ny, const BeamSection& s);

// Failure index (DESIGN 3.3, seed eq. 2.52 with tension-only strain):
// tau = (max(eps, 0) / eps_c)^2 + max(|phi_i|, |phi_j|) / phi_c; the bond breaks when > 1.
struct FailureIndex {
  double tau = 0;
  double strain_term = 0;
  double rotation_term = 0;
  bool tensile() const { return strain_term >= rotation_term; }
};
FailureIndex failure_index(const BeamDeformation& d, double length0, double eps_c, double phi_c);

// Normal-only frictionless contact spring between two discs along n (seed 2.26 without the
// shear term): active when the pair is closer than its stress-free length (elongation < 0).
// Returns the internal-force vector K_c u (same convention as BeamForces::dof; only the
// translational entries are non-zero).
Dofs6 contact_forces(double nx, double ny, double stiffness, const Dofs6& u);

}  // namespace fracsim
