#pragma once
// Elastic calibration of the lattice (DESIGN 3.2): a virtual biaxial test measures the
// in-plane (plane-strain) modulus E' and Poisson ratio nu' of the packing; beam stiffnesses
// are scaled so E' hits the target, and the beam shear ratio is tuned toward the target
// Poisson ratio where the lattice can reach it.
#include <string>

#include "fracsim/mechanics.hpp"

namespace fracsim {

struct BiaxialResult {
  double plane_strain_modulus = 0;  // E' = E / (1 - nu^2), in-plane modulus of the lattice
  double nu_inplane = 0;            // nu' = nu / (1 - nu), the lattice's in-plane ratio
  double poisson_ratio = 0;         // plane-strain nu = nu' / (1 + nu')
  double exx = 0, eyy = 0;          // interior strains (affine fit, tension positive)
  double sxx = 0, syy = 0;          // mean stresses from the wall forces (tension positive)
  double residual = 0;
};

// Left and right walls pushed in by `strain` x width / 2 each, top and bottom held: mean
// stress from the wall reactions, strain from an affine fit to the displacements of the
// particles in the central `interior_fraction` of the box (away from wall layers).
// axis 1 swaps the roles: bottom and top walls pushed, left and right held (an independent
// check of a calibration done along x).
BiaxialResult biaxial_test(const Packing& p, const MechParams& params, double strain = 1e-4,
                           double interior_fraction = 0.6, int axis = 0);

struct Calibration {
  MechParams params;              // calibrated beam modulus and shear ratio
  BiaxialResult measured;         // the lattice as calibrated
  double target_modulus = 0;      // E' target
  double target_poisson = 0;      // plane-strain nu target
  bool poisson_reachable = true;  // false: nu target above what the lattice reaches
  int tests = 0;                  // biaxial tests run
  std::string note;               // human-readable summary for the log
};

// target_modulus is E' (plane strain). With match_poisson, the shear ratio is searched in
// [min_shear_ratio, max_shear_ratio] for nu' = target_nu / (1 - target_nu); when even the
// smallest ratio gives less, it stays there and poisson_reachable is false (a 2D pair
// lattice has nu' <= 1/3, i.e. plane-strain nu <= 1/4).
Calibration calibrate(const Packing& p, MechParams base, double target_modulus, double target_nu,
                      bool match_poisson, double strain = 1e-4, double min_shear_ratio = 0.05,
                      double max_shear_ratio = 20.0);

}  // namespace fracsim
