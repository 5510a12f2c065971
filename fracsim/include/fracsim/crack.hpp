#pragma once
// Pre-existing straight cracks given in the scene (DESIGN 3.6 with cohesion 0): the bonds
// they cut start broken; an internal pressure pushes the crack faces apart without any
// flow computed (the Sneddon scene).
#include <array>
#include <vector>

#include "fracsim/mechanics.hpp"

namespace fracsim {

struct Crack {
  double cx = 0, cy = 0;      // centre (m)
  double half_length = 1;     // a (m)
  double angle = 0;           // from the x axis (rad)
  double pressure = 0;        // internal pressure (Pa)
  double fluid_pressure = 0;  // initial pore pressure of the fluid filling it (Pa), injection runs
  double cohesion = 0;        // strength factor of the cut bonds; 0: open
  double tx() const;          // unit tangent
  double ty() const;
};

// A bond the crack cuts: `s` is the signed position of the crossing along the crack from
// its centre, `plus` the particle on the side the normal (-ty, tx) points to, `tributary`
// the share of crack length whose pressure it carries.
struct CrackCut {
  int bond = -1;
  double s = 0;
  int plus = -1, minus = -1;
  double tributary = 0;
};

std::vector<CrackCut> cut_bonds(const Packing& p, const Crack& c);

// Marks the cut bonds: cohesion 0 -> natural/open (state kNatural, mode 2); otherwise their
// critical strain and rotation are scaled by the cohesion (via the returned factors list).
void open_crack(Model& m, const std::vector<CrackCut>& cuts);

// Adds the pressure load of the crack to m.f_ext, scaled by `factor` (load ramping).
void add_crack_pressure(Model& m, const Crack& c, const std::vector<CrackCut>& cuts,
                        double pressure);

// Opening of each cut (relative normal displacement of the plus and minus particles).
std::vector<double> crack_opening(const Model& m, const Crack& c, const std::vector<CrackCut>& cuts,
                                  const Eigen::VectorXd& u);

// Exact displacement of a pressurised straight crack in an infinite plane-strain medium
// (Westergaard function Z = p (z / sqrt(z^2 - a^2) - 1)), at point (x, y), for modulus E'
// and plane-strain Poisson ratio nu. Used to prescribe the far field in the Sneddon
// verification so the finite sample behaves like the infinite medium.
std::array<double, 2> sneddon_displacement(const Crack& c, double plane_strain_modulus, double nu,
                                           double x, double y);

// Holds every particle within r_max of the container edge at the exact Sneddon
// displacement of crack `c` (stiff bilateral springs, 100 x mean bond stiffness), instead
// of walls.
void prescribe_sneddon_far_field(Model& m, const Crack& c, double plane_strain_modulus, double nu);

}  // namespace fracsim
