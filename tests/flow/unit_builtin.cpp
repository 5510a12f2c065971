// Built-in forward model kernels and input checks (DESIGN 5): harmonic transmissibility and
// Peaceman well index against hand values, the factor cache, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/error.hpp"
#include "flow/builtin.hpp"
#include "support/tolerances.hpp"

using namespace flow;
using fracpipe::tol::kRoundOff;

namespace {

// Message of the exception `f` throws (which must be InputError or invalid_argument).
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const common::InputError& e) {
    return e.what();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception";
  return "";
}

Well rate_well(const std::string& name, int i, int j, double q) {
  Well w;
  w.name = name;
  w.completions = {{i, j, 0, 0.0}};
  w.control = WellControl::kRate;
  w.target = q;
  return w;
}

}  // namespace

TEST(BuiltinKernels, HarmonicTransmissibilityByHand) {
  // k_h = 2 k1 k2 / (k1 + k2) = 1.5e-13 over d = 10 m, A = 20 m^2: T = k_h A / d = 3e-13.
  EXPECT_NEAR(harmonic_transmissibility(1e-13, 5, 3e-13, 5, 20), 3e-13, 3e-13 * kRoundOff);
  // Unequal half-cells: A / (d1/k1 + d2/k2) = 1 / (1/1 + 3/2) = 0.4.
  EXPECT_NEAR(harmonic_transmissibility(1, 1, 2, 3, 1), 0.4, kRoundOff);
  // An impermeable cell closes the face.
  EXPECT_EQ(harmonic_transmissibility(1e-13, 5, 0, 5, 20), 0.0);
  EXPECT_EQ(harmonic_transmissibility(0, 5, 1e-13, 5, 20), 0.0);
  // 1e8 contrast: the low side governs, T = 1 / (1/1e-12 + 1/1e-20) ~ 2 k_low A / d (d = 2).
  EXPECT_NEAR(harmonic_transmissibility(1e-12, 1, 1e-20, 1, 1), 1e-20 / (1 + 1e-8),
              1e-20 * kRoundOff);
}

TEST(BuiltinKernels, FaceTransmissibilityOfGrid) {
  Grid g = Grid::uniform(2, 2, 2, 10, 4, 2, 1e-13, 0.2);
  g.kx[1] = 3e-13;                 // x face between cells 0 and 1: A = dy dz = 8, d = 10
  g.ky[g.index(0, 1, 0)] = 3e-13;  // y face between cells 0 and 2: A = dx dz = 20, d = 4
  g.kz[g.index(0, 0, 1)] = 0;      // z face between cells 0 and 4 closed
  EXPECT_NEAR(face_transmissibility(g, 0, 0), 1.5e-13 * 8 / 10, 1e-25);
  EXPECT_NEAR(face_transmissibility(g, 0, 1), 1.5e-13 * 20 / 4, 1e-25);
  EXPECT_EQ(face_transmissibility(g, 0, 2), 0.0);
  EXPECT_NEAR(face_transmissibility(g, 1, 1), 1e-13 * 20 / 4, 1e-25);
}

TEST(BuiltinKernels, PeacemanIsotropicByHand) {
  // Square cell, kx = ky: r_eq = 0.28 sqrt(2) dx / 2 = 0.19799 dx.
  EXPECT_NEAR(peaceman_radius(1e-13, 1e-13, 10, 10), 1.9798989873223334, 1e-14);
  // WI = 2 pi k dz / (mu ln(r_eq / r_w)), dz = 5 m, mu = 1 cP, r_w = 0.1 m.
  EXPECT_NEAR(peaceman_well_index(1e-13, 1e-13, 10, 10, 5, 0.1, 0, 1e-3), 1.0522374459131184e-09,
              1.0522374459131184e-09 * 1e-13);
}

TEST(BuiltinKernels, PeacemanAnisotropicByHand) {
  // ky / kx = 1/16: sqrt ratios 1/4 and 4, fourth roots 1/2 and 2; dx = 10, dy = 5:
  // r_eq = 0.28 sqrt(0.25 * 100 + 4 * 25) / 2.5 = 1.2522 m.
  const double kx = 1e-13, ky = kx / 16;
  EXPECT_NEAR(peaceman_radius(kx, ky, 10, 5), 1.2521980673998825, 1e-14);
  // Swapping the axes swaps nothing physical.
  EXPECT_NEAR(peaceman_radius(ky, kx, 5, 10), 1.2521980673998825, 1e-14);
  // sqrt(kx ky) = 2.5e-14, dz = 3, mu = 2 cP, r_w = 0.1, skin = 2.
  EXPECT_NEAR(peaceman_well_index(kx, ky, 10, 5, 3, 0.1, 2, 2e-3), 5.204201012043962e-11,
              5.204201012043962e-11 * 1e-13);
  // The model uses the same index for a Peaceman completion.
  Grid g = Grid::uniform(3, 3, 1, 10, 5, 3, kx, 0.1);
  g.ky.assign(9, ky);
  Well w = rate_well("P", 1, 1, -1e-4);
  w.skin = 2;
  BuiltinModel model(g, Fluid{2e-3, 1e-9, 0}, {w});
  EXPECT_NEAR(model.well_indices(0)[0], 5.204201012043962e-11, 5.204201012043962e-11 * 1e-13);
}

TEST(BuiltinKernels, PeacemanRejectsWellWiderThanItsCell) {
  const std::string msg =
      error_of([] { peaceman_well_index(1e-13, 1e-13, 1, 1, 1, 0.5, 0, 1e-3); });
  EXPECT_NE(msg.find("ln(r_eq / r_w)"), std::string::npos) << msg;
}

TEST(BuiltinModel, SingleCellRateWellStoresExactlyWhatIsInjected) {
  // One cell, closed: dp = q dt / (V phi c_t).
  const Grid g = Grid::uniform(1, 1, 1, 10, 10, 10, 1e-13, 0.25);
  BuiltinModel model(g, Fluid{1e-3, 1e-9, 1e7}, {rate_well("I", 0, 0, 1e-3)});
  const StepReport r = model.step(100);
  EXPECT_NEAR(model.state().pressure[0], 1e7 + 1e-3 * 100 / (1000 * 0.25 * 1e-9), 1e-6);
  EXPECT_LE(r.mass_balance_error, 1e-12);
  EXPECT_DOUBLE_EQ(r.wells[0].rate, 1e-3);
  // Flowing pressure from WI: q = WI (p_w - p).
  const double wi = model.well_indices(0)[0];
  EXPECT_NEAR(r.wells[0].bhp, model.state().pressure[0] + 1e-3 / wi, 1e-6);
  EXPECT_DOUBLE_EQ(r.time, 100);
}

TEST(BuiltinModel, FactorIsReusedWhileDtAndControlModesStay) {
  const Grid g = Grid::uniform(4, 4, 1, 10, 10, 10, 1e-13, 0.2);
  Well prod = rate_well("P", 0, 0, -1e-4);
  Well inj = rate_well("I", 3, 3, 1e-4);
  BuiltinModel model(g, Fluid{1e-3, 1e-9, 2e7}, {prod, inj});
  EXPECT_EQ(model.stats().analyses, 1);
  for (int s = 0; s < 3; ++s) model.step(10);
  EXPECT_EQ(model.stats().factorizations, 1);
  model.set_control(1, WellControl::kRate, 2e-4);  // new target, same mode
  model.step(10);
  EXPECT_EQ(model.stats().factorizations, 1);
  model.set_control(1, WellControl::kBhp, 2.1e7);  // mode switch
  const StepReport r = model.step(10);
  EXPECT_TRUE(r.refactored);
  EXPECT_EQ(model.stats().factorizations, 2);
  EXPECT_GT(r.wells[1].rate, 0);  // the BHP above the reservoir pressure injects
  EXPECT_DOUBLE_EQ(r.wells[1].bhp, 2.1e7);
  model.step(20);  // new dt
  EXPECT_EQ(model.stats().factorizations, 3);
  EXPECT_EQ(model.stats().analyses, 1);
}

TEST(BuiltinBadInput, ZeroCells) {
  const std::string msg =
      error_of([] { BuiltinModel m(Grid::uniform(0, 5, 1, 1, 1, 1, 1e-13, 0.2), Fluid{}, {}); });
  EXPECT_NE(msg.find("grid.nx"), std::string::npos) << msg;
  EXPECT_NE(msg.find("at least one cell"), std::string::npos) << msg;
}

TEST(BuiltinBadInput, NegativePermeability) {
  Grid g = Grid::uniform(3, 3, 1, 1, 1, 1, 1e-13, 0.2);
  g.ky[4] = -1e-15;
  const std::string msg = error_of([&] { BuiltinModel m(g, Fluid{}, {}); });
  EXPECT_NE(msg.find("grid.ky[4]"), std::string::npos) << msg;
  EXPECT_NE(msg.find(">= 0"), std::string::npos) << msg;
}

TEST(BuiltinBadInput, PorosityAndFluid) {
  Grid g = Grid::uniform(3, 3, 1, 1, 1, 1, 1e-13, 0.2);
  g.porosity[2] = 0;
  EXPECT_NE(error_of([&] { BuiltinModel m(g, Fluid{}, {}); }).find("grid.porosity[2]"),
            std::string::npos);
  const Grid ok = Grid::uniform(3, 3, 1, 1, 1, 1, 1e-13, 0.2);
  EXPECT_NE(error_of([&] {
              BuiltinModel m(ok, Fluid{0, 1e-9, 0}, {});
            }).find("fluid.viscosity"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              BuiltinModel m(ok, Fluid{1e-3, 0, 0}, {});
            }).find("fluid.total_compressibility"),
            std::string::npos);
}

TEST(BuiltinBadInput, WellOutsideGrid) {
  const Grid g = Grid::uniform(3, 3, 1, 1, 1, 1, 1e-13, 0.2);
  const std::string msg =
      error_of([&] { BuiltinModel m(g, Fluid{}, {rate_well("PROD", 3, 1, -1e-4)}); });
  EXPECT_NE(msg.find("wells[0].completions[0]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'PROD'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("outside the 3 x 3 x 1 grid"), std::string::npos) << msg;
}

TEST(BuiltinBadInput, WellsOtherwiseWrong) {
  const Grid g = Grid::uniform(3, 3, 1, 1, 1, 1, 1e-13, 0.2);
  Well none = rate_well("A", 1, 1, 0);
  none.completions.clear();
  EXPECT_NE(error_of([&] { BuiltinModel m(g, Fluid{}, {none}); }).find("at least one"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              BuiltinModel m(g, Fluid{}, {rate_well("A", 1, 1, 0), rate_well("A", 0, 0, 0)});
            }).find("duplicate well name"),
            std::string::npos);
  Well twice = rate_well("A", 1, 1, 0);
  twice.completions.push_back(twice.completions[0]);
  EXPECT_NE(error_of([&] { BuiltinModel m(g, Fluid{}, {twice}); }).find("completed twice"),
            std::string::npos);
  Grid tight = g;
  tight.kx[4] = 0;
  EXPECT_NE(error_of([&] {
              BuiltinModel m(tight, Fluid{}, {rate_well("A", 1, 1, 0)});
            }).find("zero horizontal permeability"),
            std::string::npos);
  Well nan_target = rate_well("A", 1, 1, std::nan(""));
  EXPECT_NE(error_of([&] { BuiltinModel m(g, Fluid{}, {nan_target}); }).find("target"),
            std::string::npos);
}

TEST(BuiltinBadInput, StepAndState) {
  const Grid g = Grid::uniform(3, 3, 1, 1, 1, 1, 1e-13, 0.2);
  BuiltinModel m(g, Fluid{}, {});
  EXPECT_NE(error_of([&] { m.step(0); }).find("time step"), std::string::npos);
  EXPECT_NE(error_of([&] { m.step(-1); }).find("time step"), std::string::npos);
  State s;
  s.pressure.assign(8, 0.0);
  EXPECT_NE(error_of([&] { m.set_state(s); }).find("expected 9 cell pressures"), std::string::npos);
  s.pressure.assign(9, 0.0);
  s.pressure[3] = std::nan("");
  EXPECT_NE(error_of([&] { m.set_state(s); }).find("cell 3"), std::string::npos);
}
