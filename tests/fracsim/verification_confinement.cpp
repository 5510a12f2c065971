// Confinement and the failure criterion (mechanics.failure_strain). Linear fracture
// mechanics superposes the in-situ stress: a crack pressurised against a confining stress S
// starts to grow when (p - S) sqrt(pi a) = K_Ic, so the net initiation pressure p - S does
// not depend on S. The lattice's criterion on the total strain (DESIGN 3.3) makes the tip
// bond first undo its in-situ compression, which raises the net pressure by about
// S / (E' eps_c) times its unconfined value; measuring the strain from the in-situ state
// (`induced`) restores the superposition. Scene: a 2 m crack at the centre of a 10 m block
// (~2 500 discs, walls), pressure ramped to 30 MPa in 300 steps, isotropic S = 0 or 10 MPa.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "fracsim/run.hpp"

using namespace fracsim;

namespace {
constexpr double kMaxPressure = 30e6;
constexpr int kSteps = 300;
// The rock of both scenes (the permeability and porosity matter only to the second).
const std::string kRock =
    "rock: {youngs_modulus: 40 GPa, poisson_ratio: 0.2, permeability: 1 nD, porosity: 0.1,\n"
    "       critical_strain: {mean: 3.0e-4, sd: 0}, critical_rotation: {mean: 0.005 rad, sd: 0 "
    "rad}}\n";

// The scene quietly, without the packing cache.
RunResult run_quiet(const std::string& text, const std::string& name) {
  Scene sc = parse_scene(text, name);
  RunOptions o;
  o.cache_dir = "-";
  o.quiet = true;
  return simulate(sc, o);
}

// Crack pressure at the first break (Pa).
double initiation_pressure(double s, const std::string& failure_strain) {
  const std::string text =
      "seed: 3\n"
      "domain: {width: 10 m, height: 10 m}\n"
      "particles: {r_min: 0.08 m, r_max: 0.12 m}\n" +
      kRock + "mechanics: {calibrate_poisson: false, max_breaks_per_step: 1, failure_strain: " +
      failure_strain + "}\n" + "stress: {s_hmin: " + std::to_string(s / 1e6) +
      " MPa, s_hmax: " + std::to_string(s / 1e6) +
      " MPa}\n"
      "cracks:\n"
      "  - {center: [5 m, 5 m], length: 2 m, angle: 0 deg, pressure: " +
      std::to_string(kMaxPressure / 1e6) + " MPa}\n" + "load: {steps: " + std::to_string(kSteps) +
      "}\n"
      "output: {snapshot_every: 0}\n";
  const RunResult r = run_quiet(text, "confinement");
  EXPECT_FALSE(r.events.empty()) << "no break up to " << kMaxPressure / 1e6 << " MPa";
  if (r.events.empty()) return kMaxPressure;
  return r.events.front().time * kMaxPressure;  // time = load fraction in a dry run
}
}  // namespace

TEST(Confinement, InducedStrainKeepsTheNetInitiationPressure) {
  const double s = 10e6;
  const double p0 = initiation_pressure(0, "induced");
  const double pi = initiation_pressure(s, "induced");
  const double pt = initiation_pressure(s, "total");
  const double ratio_induced = (pi - s) / p0, ratio_total = (pt - s) / p0;
  std::printf(
      "unconfined p_init %.4g MPa; S = 10 MPa: induced p - S = %.4g MPa (ratio %.3f), total "
      "p - S = %.4g MPa (ratio %.3f; S / (E' eps_c) = %.2f)\n",
      p0 / 1e6, (pi - s) / 1e6, ratio_induced, (pt - s) / 1e6, ratio_total, s / (41.67e9 * 3e-4));
  // Superposition: within 10% (two ramp steps of 0.1 MPa and the lattice's contact
  // stiffness at the closed faces, which carry S until p exceeds it).
  EXPECT_NEAR(ratio_induced, 1.0, 0.10);
  // The total-strain criterion's confinement penalty is what `induced` removes: at least
  // half the estimate S / (E' eps_c) = 0.8 shows up.
  EXPECT_GT(ratio_total, 1.4);
}

// A fluid-filled notch at or below its closure stress: in a continuum the fluid only takes
// over the load the closed faces carried, and nothing changes. cases/verification/
// kgd_small.yaml's 0.8 m notch (3 709 discs) at 100 MPa all round, filled at 50 and 100 MPa
// before pumping (cracks[].fluid_pressure), 10 ms at 1e-9 m^3/s. With the total-strain
// criterion no bond breaks (measured 2026-12-25: 0 and 0; 0.3 s each). With `induced` the
// face bonds break at half the closure stress (measured: 4 at 50 MPa, 10 at 100 MPa): a
// crack pore's pressure pushes its three discs apart, so the intact face bonds beside the
// notch are stretched by the pressure itself, which the total criterion sets against their
// in-situ compression and `induced` does not. On the 24 m block of kgd_viscous_confined.yaml
// the onset lies between 30 and 40 MPa (2.5-3.3 E eps_c), so that stretch is about p / (3 E).
// This is the cloud of breaks of the confined viscous KGD and of the chapter 3 scenes with
// `induced` (docs/verification.md); the second half pins it, so that the warning fracsim
// logs for `induced` with fluid stays true.
namespace {
RunResult filled_notch(double fluid_pressure_mpa, const std::string& failure_strain) {
  const std::string text =
      "seed: 3\n"
      "domain: {width: 12 m, height: 12 m, thickness: 1 m, boundary: walls}\n"
      "particles: {r_min: 0.08 m, r_max: 0.12 m}\n" +
      kRock + "mechanics: {calibrate_poisson: false, failure_strain: " + failure_strain +
      "}\n"
      "stress: {s_hmin: 100 MPa, s_hmax: 100 MPa}\n"
      "fluid: {viscosity: 0.1 cP, compressibility: 4.5e-10 1/Pa}\n"
      "flow: {residual_aperture: 10 um}\n"
      "cracks:\n"
      "  - {center: [6 m, 6 m], length: 0.8 m, angle: 0 deg, pressure: 0 MPa, fluid_pressure: " +
      std::to_string(fluid_pressure_mpa) +
      " MPa}\n"
      "injection:\n"
      "  - {at: [6 m, 6 m], rate: 1.0e-9 m^3/s}\n"
      "time: {end: 0.01 s, step: 1 ms, max_step: 5 ms}\n"
      "output: {snapshot_every: 0}\n";
  return run_quiet(text, "filled notch");
}
}  // namespace

TEST(Confinement, FilledNotchAtOrBelowItsClosureBreaksNoBond) {
  for (double fp : {50.0, 100.0}) {
    const RunResult r = filled_notch(fp, "total");
    EXPECT_EQ(r.events.size(), 0u) << "total, filled at " << fp << " MPa";
    EXPECT_LE(r.max_mass_balance_error, 1e-8);
    EXPECT_NEAR(r.end_time, 0.01, 1e-12);
  }
  const RunResult induced = filled_notch(50.0, "induced");
  EXPECT_GE(induced.events.size(), 1u) << "induced no longer breaks the filled notch's faces: "
                                          "revise the warning and docs/verification.md";
}
