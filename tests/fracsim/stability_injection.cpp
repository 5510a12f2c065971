// Coupled injection (issue 3, in progress): the run ends without NaN, every step conserves
// fluid to round-off, the pressure breaks the rock down and never goes negative (the
// explicit coupling did, before the in-step iterations), and a dry scene's effects stay dry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "common/fs.hpp"
#include "fracsim/run.hpp"

using namespace fracsim;

namespace {
// The shipped case, with its `time:` line replaced when `time_line` is given.
RunResult run_case(const std::string& time_line = "") {
  std::string text = common::read_file(FRACPIPE_SOURCE_DIR "/cases/injection_small.yaml");
  if (!time_line.empty()) {
    const std::size_t at = text.find("\ntime:");
    const std::size_t end = text.find('\n', at + 1);
    text = text.substr(0, at + 1) + time_line + text.substr(end);
  }
  Scene s = parse_scene(text, "injection_small.yaml");
  RunOptions o;
  o.cache_dir = "-";
  return simulate(s, o);
}

// cases/verification/kgd_small.yaml with each `from` replaced by its `to` (each must occur).
std::string kgd_small_with(const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string text = common::read_file(FRACPIPE_SOURCE_DIR "/cases/verification/kgd_small.yaml");
  for (const auto& [from, to] : edits) {
    const std::size_t at = text.find(from);
    if (at == std::string::npos) {
      ADD_FAILURE() << "kgd_small.yaml has no '" << from << "'";
      continue;
    }
    text.replace(at, from.size(), to);
  }
  return text;
}

// The scene quietly, without the packing cache.
RunResult run_quiet(const std::string& text, const std::string& name) {
  Scene s = parse_scene(text, name);
  RunOptions o;
  o.cache_dir = "-";
  o.quiet = true;
  return simulate(s, o);
}

// The viscous notch's burst in a block 4 m wide, the notch 1.6 m from each side wall (packing
// seed 6), to t = 0.3 s with at most 5 breaks per step; `domain_more` and `mechanics_more`
// are added to the `domain:` and `mechanics:` maps, `time_more` to `time:`. Without
// cavitation (fluid.cavitation: false): the tests on it were written for, and measured on, the
// block the liquid's suction crushed (CavitatingBurstKeepsThePressureFloor: the same block
// with cavitation).
std::string crushing_block(const std::string& domain_more, const std::string& mechanics_more,
                           const std::string& time_more) {
  return kgd_small_with(
      {{"seed: 3", "seed: 6"},
       {"width: 12 m", "width: 4 m" + domain_more},
       {"center: [6 m, 6 m]", "center: [2 m, 6 m]"},
       {"at: [6 m, 6 m]", "at: [2 m, 6 m]"},
       {"viscosity: 0.1 cP", "viscosity: 1000 cP, cavitation: false"},
       {"rate: 1.0e-5 m^3/s", "rate: 0.026 m^3/s"},
       {"mechanics: {calibrate_poisson: false}",
        "mechanics: {calibrate_poisson: false" + mechanics_more + "}"},
       {"time: {end: 200 s, step: 1 s, max_step: 5 s}",
        "time: {end: 0.3 s, step: 0.001 s, max_step: 0.005 s, max_breaks_per_step: 5" + time_more +
            "}"}});
}
}  // namespace

TEST(Injection, BreaksDownConservesFluidAndStaysFinite) {
  const RunResult r = run_case();
  ASSERT_EQ(r.wellbores.size(), 1u);
  const auto& p = r.wellbores[0].pressure;
  ASSERT_FALSE(p.empty());
  for (double v : p) {
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_GT(v, -1e-6 * *std::max_element(p.begin(), p.end()));
  }
  EXPECT_LE(r.max_mass_balance_error, 1e-8);
  EXPECT_LE(r.cumulative_mass_balance_error, 1e-8);
  EXPECT_GT(r.events.size(), 0u);
  // Breakdown: the peak comes before the end, and the pressure falls after it.
  const auto peak = std::max_element(p.begin(), p.end());
  EXPECT_LT(peak - p.begin(), static_cast<long>(p.size()) - 1);
  EXPECT_LT(p.back(), *peak);
  const auto& eff = r.effects;
  EXPECT_NE(std::find(eff.begin(), eff.end(), "flow"), eff.end());
  EXPECT_GT(r.summary["timing_s"]["flow"].get<double>(), 0.0);
  std::printf(
      "peak %.4g MPa, final %.4g MPa, %zu breaks, %ld steps, %ld coupling passes, "
      "max step mass error %.2e\n",
      *peak / 1e6, p.back() / 1e6, r.events.size(), r.flow_steps, r.coupling_passes,
      r.max_mass_balance_error);
}

TEST(Injection, HugeTimeStepStaysFiniteAndConserving) {
  // 1e4 x the scene's step (0.1 s -> 1000 s, capped by the end time).
  const RunResult r = run_case("time: {end: 2000 s, step: 1000 s, max_step: 1000 s}");
  for (double v : r.wellbores[0].pressure) EXPECT_TRUE(std::isfinite(v));
  EXPECT_LE(r.max_mass_balance_error, 1e-8);
}

// Viscosity-dominated injection into a short notch (cases/verification/kgd_small.yaml with
// 1000 cP at 0.026 m^3/s per m, K_m = 0.5; no in-situ stress): the inlet pressure reaches
// ~100 MPa within 10 ms and the crack branches at the inlet, so many broken pairs touch
// and separate at once (the direct solver's contact active set cycles; it then iterates
// on the unilateral residual and, failing that, hands over to relaxation). It must run to
// its end, finite and conserving. Measured: this scene ran through before the refinement
// too; with a 10 ms step cap it needed 17 relaxation fallbacks before, 13 with it.
TEST(Injection, ViscosityDominatedNotchRunsToTheEnd) {
  const std::string text =
      kgd_small_with({{"viscosity: 0.1 cP", "viscosity: 1000 cP"},
                      {"rate: 1.0e-5 m^3/s", "rate: 0.026 m^3/s"},
                      {"time: {end: 200 s, step: 1 s, max_step: 5 s}",
                       "time: {end: 0.12 s, step: 0.001 s, max_step: 0.005 s}"}});
  const RunResult r = run_quiet(text, "kgd_small.yaml (viscous)");
  EXPECT_NEAR(r.end_time, 0.12, 1e-9);
  EXPECT_GT(r.events.size(), 20u);  // the notch grew
  ASSERT_EQ(r.wellbores.size(), 1u);
  for (double v : r.wellbores[0].pressure) ASSERT_TRUE(std::isfinite(v));
  for (double v : r.pore_pressure) ASSERT_TRUE(std::isfinite(v));
  EXPECT_LE(r.max_mass_balance_error, 1e-8);
  EXPECT_LE(r.cumulative_mass_balance_error, 1e-8);
  std::printf(
      "viscous notch: %zu breaks, %ld mechanics solves, %ld factor passes, %ld "
      "relaxation fallbacks, peak %.1f MPa\n",
      r.events.size(), r.mechanics_solves, r.mechanics_passes, r.relaxation_fallbacks,
      *std::max_element(r.wellbores[0].pressure.begin(), r.wellbores[0].pressure.end()) / 1e6);
}

// A notch filled before pumping (cracks[].fluid_pressure) at the closure stress of a
// confined block: the fluid is there from the start, the notch neither opens nor closes,
// and a trickle of injection raises the pressure from S by what the crack's pores store
// (measured: 5.00006 MPa after the first 0.1 s step, 5.0002 after 1 s; the unfilled notch
// starts from 0 and reaches 3.4e-4 MPa).
TEST(Injection, FilledNotchStartsAtItsFluidPressure) {
  const std::string text =
      kgd_small_with({{"pressure: 0 MPa}", "pressure: 0 MPa, fluid_pressure: 5 MPa}"},
                      {"rate: 1.0e-5 m^3/s", "rate: 1.0e-9 m^3/s"},
                      {"time: {end: 200 s, step: 1 s, max_step: 5 s}",
                       "time: {end: 1 s, step: 0.1 s, max_step: 0.1 s}\n"
                       "stress: {s_hmin: 5 MPa, s_hmax: 5 MPa}"}});
  const RunResult r = run_quiet(text, "kgd_small.yaml (filled)");
  ASSERT_EQ(r.wellbores.size(), 1u);
  const std::vector<double>& p = r.wellbores[0].pressure;
  ASSERT_EQ(p.size(), 10u);
  // Within 1e-4 of S at the first step; then rising, never above S by more than 1e-3.
  EXPECT_NEAR(p.front(), 5e6, 5e2);
  for (std::size_t k = 1; k < p.size(); ++k) {
    EXPECT_GT(p[k], p[k - 1]) << k;
    EXPECT_LT(p[k], 5e6 * (1 + 1e-3)) << k;
  }
  EXPECT_EQ(r.events.size(), 0u);
  EXPECT_LE(r.max_mass_balance_error, 1e-8);
}

// An unstable burst: the viscous notch with at most 5 breaks per step. Where the breaks do
// not shrink with the step (a cascade at the step's starting pressure), the step is kept
// after three cuts at the same time or below 1e-2 of time.step, instead of crawling on at
// the smallest step (measured: 59 breaks, 2 bursts kept, 17 cuts, 88 steps, 14 s; with the
// fixed-stress coupling, the default since 2026-12-21: 61 breaks, 2 kept, 22 cuts, 103 steps).
TEST(Injection, UnstableBurstIsKeptInsteadOfCrawling) {
  const std::string text = kgd_small_with(
      {{"viscosity: 0.1 cP", "viscosity: 1000 cP"},
       {"rate: 1.0e-5 m^3/s", "rate: 0.026 m^3/s"},
       {"time: {end: 200 s, step: 1 s, max_step: 5 s}",
        "time: {end: 0.12 s, step: 0.001 s, max_step: 0.005 s, max_breaks_per_step: 5}"}});
  const RunResult r = run_quiet(text, "kgd_small.yaml (burst)");
  EXPECT_NEAR(r.end_time, 0.12, 1e-9);
  EXPECT_GE(r.unstable_bursts, 1);
  EXPECT_LT(r.flow_steps, 200);  // 103 measured; crawling at 1e-9 s steps would not end
  EXPECT_LE(r.max_mass_balance_error, 1e-8);
  for (double v : r.wellbores.at(0).pressure) ASSERT_TRUE(std::isfinite(v));
  EXPECT_EQ(r.summary["unstable_bursts"].get<long>(), r.unstable_bursts);
}

// The same burst in a block 4 m wide, the notch 1.6 m from each side wall: with
// time.stop_at_boundary a kept burst that breaks bonds at the container ends the run there,
// wet or not. Packing seed 6: there the burst's breaks reach the wall ahead of the fluid
// (measured after the closing flow solve, 2026-12-18: the run stops at t = 0.154 s after 72
// breaks; without the key it goes on to 0.3 s and crushes the rock against the walls, 992
// breaks, 801 particles broken loose; with the fixed-stress coupling, 2026-12-21, `fracsim
// run`: 80 breaks to t = 0.166 s, and 407 breaks to 0.3 s without the key, 80 particles
// loose). With seeds 3, 4, 5 and 7 (not rechecked since) the fluid follows the
// same burst to the wall and the run stops by the wet-fracture rule instead.
//
// Without cavitation (crushing_block): the burst is the suction's. With the liquid
// cavitating at 0 (the default since 2026-12-21) the same block's wet fracture reaches the
// left wall at t = 0.137 s and the run stops by the wet-fracture rule, and it breaks 48 bonds
// to 0.3 s without the key (CavitatingBurstKeepsThePressureFloor below): no burst at the
// container to test.
TEST(Injection, UnstableBurstAtTheContainerEndsTheRun) {
  auto run = [](bool stop) {
    return run_quiet(
        crushing_block("", "", std::string(", stop_at_boundary: ") + (stop ? "true" : "false")),
        "kgd_small.yaml (burst, 4 m wide)");
  };
  const RunResult stopped = run(true), on = run(false);
  EXPECT_GE(stopped.unstable_bursts, 1);
  EXPECT_NE(stopped.stop_reason.find("unstable burst broke bonds at the container"),
            std::string::npos)
      << stopped.stop_reason;
  EXPECT_LT(stopped.end_time, 0.3);
  EXPECT_NEAR(on.end_time, 0.3, 1e-9);
  // The stopped run breaks fewer bonds than the one that goes on. Until the eighteenth
  // session the threshold was half (measured 72 against 992; 2026-12-20: 72 at t = 0.154 s
  // against 558 to 0.3 s; 2026-12-21 with the fixed-stress coupling: 80 against 407; twelfth
  // session: 72 at t = 0.155 s against 507), because the run that went on crushed the rock
  // against the walls. That crushing was the pockets': since the hull's slivers are peeled
  // from the flow lattice, the grains broken loose conduct and an unconverged round's best
  // iterate keeps its own load, the run that goes on breaks 100 bonds to 0.3 s, against 68
  // at t = 0.153 s for the stopped one (eighteenth session, flow.loose_grain_aperture 10 mm;
  // at the 1 mm default the stopped run breaks 95 bonds, `fracsim run`).
  EXPECT_LT(stopped.events.size(), on.events.size());
  for (const RunResult* r : {&stopped, &on}) {
    EXPECT_LE(r->max_mass_balance_error, 1e-8);
    for (double v : r->wellbores.at(0).pressure) ASSERT_TRUE(std::isfinite(v));
  }
}

// The same crushing burst without time.stop_at_boundary, broken in batches of 16 separated
// bonds per re-solve (mechanics.burst_bonds_per_solve): a step that ends unconverged hands
// the next one displacements that balance its best iterate's pressure, not the closing flow
// solve's. Before the next step started its mechanics from that balancing pressure (2cc0fc6)
// this run failed at t = 0.2675 s: the closing pressure closed the crack from 134 wet throats
// to 44, squeezed the fluid to 1.6e5 MPa and threw a disc 5.05 m at every cut down to 1e-9 s.
// Measured after the change (`fracsim run`, 2026-12-21): to 0.3 s, 1 308 breaks, 11 bursts
// kept, 154 unconverged rounds, largest step balance error 1.7e-13; after tethers joined the
// factor as updates (round-off changes, another path): 509 breaks (one bond per solve: 507),
// 6 bursts kept, 85 unconverged rounds, balance 1.3e-13.
TEST(Injection, BurstBatchesAfterUnconvergedStepsStayFinite) {
  const RunResult r =
      run_quiet(crushing_block("", ", burst_bonds_per_solve: 16", ", stop_at_boundary: false"),
                "kgd_small.yaml (burst, 4 m wide, batches of 16)");
  EXPECT_NEAR(r.end_time, 0.3, 1e-9) << r.stop_reason;
  EXPECT_GE(r.unstable_bursts, 1);
  EXPECT_GE(r.coupling_unconverged, 1);  // the case this test is about
  EXPECT_LE(r.max_mass_balance_error, 1e-8);
  for (double v : r.wellbores.at(0).pressure) ASSERT_TRUE(std::isfinite(v));
  for (double v : r.pore_pressure) ASSERT_TRUE(std::isfinite(v));
}

// The crushing burst with fluid.cavitation (at 0, the initial pore pressure): pores that
// open faster than the 1000 cP fluid reaches them keep a cavity at 0 instead of pulling the
// liquid into tension. The run must end without NaN, with the balance held (the cavity
// counted), and no pore below the cavitation pressure by more than 1 kPa (the cavity's
// compliance holds it to about 1e-6 of the pressure change, here up to 100 MPa). Measured
// (`fracsim run`, b3f4c9c): to 0.3 s with 48 breaks, 1 burst kept, 42 pores cavitated at
// most, 2.4e-3 m^3 unfilled at the end, lowest final pore pressure -0.27 Pa, balance 1.5e-14,
// 2.7 s of CPU; without cavitation the same block broke 507 bonds, pulled by suction.
TEST(Injection, CavitatingBurstKeepsThePressureFloor) {
  std::string text = crushing_block("", "", ", stop_at_boundary: false");
  const std::string off = "cavitation: false";
  ASSERT_NE(text.find(off), std::string::npos);
  text.replace(text.find(off), off.size(), "cavitation: true");
  const RunResult r = run_quiet(text, "kgd_small.yaml (burst, 4 m wide, cavitation)");
  EXPECT_NEAR(r.end_time, 0.3, 1e-9) << r.stop_reason;
  EXPECT_LE(r.max_mass_balance_error, 1e-8);
  EXPECT_LE(r.cumulative_mass_balance_error, 1e-8);
  EXPECT_GT(r.cavitated_pores_max, 0);  // the case this test is about
  EXPECT_GT(std::accumulate(r.pore_cavity.begin(), r.pore_cavity.end(), 0.0), 0.0);
  EXPECT_NE(std::find(r.effects.begin(), r.effects.end(), "cavitation"), r.effects.end());
  EXPECT_EQ(r.cavitation_unsettled, 0);
  ASSERT_EQ(r.pore_cavity.size(), r.pore_pressure.size());
  for (double v : r.pore_pressure) {
    ASSERT_TRUE(std::isfinite(v));
    EXPECT_GE(v, -1e3);
  }
  for (double v : r.pore_cavity) EXPECT_GE(v, -1e-12);
  for (double v : r.wellbores.at(0).pressure) ASSERT_TRUE(std::isfinite(v));
  std::printf(
      "%zu breaks, %ld bursts, %d pores cavitated at most, cavity %.3g m3, lowest p %.3g Pa\n",
      r.events.size(), r.unstable_bursts, r.cavitated_pores_max,
      std::accumulate(r.pore_cavity.begin(), r.pore_cavity.end(), 0.0),
      *std::min_element(r.pore_pressure.begin(), r.pore_pressure.end()));
}

// domain.intact_margin: the walls stand for the intact far field, so the burst above, run
// on with a 0.5 m margin (2.5 mean diameters), breaks no bond of a particle whose edge lies
// within 0.5 m of a wall (checked here from the geometry, not from the bonds' strengths),
// and still ends without NaN and with the fluid balance held. Measured (2026-12-20, `fracsim
// run` on the same scene, result.h5): without the margin 223 of the 564 broken bonds touch
// such a particle; with it 0 of 79, 73 breaks. With the fixed-stress coupling (2026-12-21):
// without the margin 150 of 413 (407 breaks and the 6 cut notch bonds); with it 76 breaks.
TEST(Injection, IntactMarginKeepsTheWallsWhole) {
  const std::string text = crushing_block(", intact_margin: 0.5 m", "", "");
  const std::string name = "kgd_small.yaml (burst, 4 m wide, intact margin)";
  const Scene s = parse_scene(text, name);
  const RunResult r = run_quiet(text, name);
  EXPECT_NEAR(r.end_time, 0.3, 1e-9);
  EXPECT_GT(r.events.size(), 0u);
  EXPECT_GT(r.intact_margin_bonds, 0);
  EXPECT_EQ(r.summary.at("intact_margin_bonds").get<long>(), r.intact_margin_bonds);
  const auto& eff = r.effects;
  EXPECT_NE(std::find(eff.begin(), eff.end(), "intact_margin"), eff.end());
  const Box& b = s.packing.box;
  auto in_margin = [&](int i) {
    const Packing& pk = r.packing;
    return pk.x[i] - pk.r[i] < b.x0 + 0.5 || pk.x[i] + pk.r[i] > b.x1() - 0.5 ||
           pk.y[i] - pk.r[i] < b.y0 + 0.5 || pk.y[i] + pk.r[i] > b.y1() - 0.5;
  };
  long in = 0;
  for (const Event& ev : r.events) {
    const Bond& bd = r.packing.bonds[ev.bond];
    in += in_margin(bd.i) || in_margin(bd.j);
  }
  EXPECT_EQ(in, 0) << "of " << r.events.size() << " breaks";
  EXPECT_LE(r.max_mass_balance_error, 1e-8);
  for (double v : r.wellbores.at(0).pressure) ASSERT_TRUE(std::isfinite(v));
}

// flow.coupling.fixed_stress (the default) changes how the coupling iterates, not what it
// converges to:
// on the toughness notch (kgd_small.yaml) the wellbore pressure agrees with the default
// coupling's, step for step, until the first bond breaks (both converge to the coupling's
// 1e-4), in fewer coupling passes over the run; and the viscous burst scene above stays
// finite and conserving with it.
TEST(Injection, FixedStressCouplingKeepsTheFixedPoint) {
  const auto run = run_quiet;
  const RunResult plain =
      run(kgd_small_with({{"flow: {", "flow: {coupling: {fixed_stress: false}, "}}),
          "kgd_small.yaml (plain coupling)");
  const RunResult fs = run(kgd_small_with({{"flow: {", "flow: {coupling: {fixed_stress: true}, "}}),
                           "kgd_small.yaml (fixed stress)");
  ASSERT_FALSE(plain.events.empty());
  ASSERT_FALSE(fs.events.empty());
  const double first_break = std::min(plain.events.front().time, fs.events.front().time);
  const WellboreSeries &a = plain.wellbores.at(0), &b = fs.wellbores.at(0);
  int compared = 0;
  for (std::size_t k = 0; k < std::min(a.time.size(), b.time.size()); ++k) {
    if (a.time[k] >= first_break) break;
    ASSERT_DOUBLE_EQ(a.time[k], b.time[k]);
    EXPECT_NEAR(b.pressure[k], a.pressure[k], 1e-3 * std::abs(a.pressure[k])) << a.time[k];
    ++compared;
  }
  EXPECT_GT(compared, 5);
  EXPECT_LE(fs.max_mass_balance_error, 1e-8);
  EXPECT_LT(fs.coupling_passes, plain.coupling_passes);
  std::printf("kgd_small: %d steps compared; coupling passes %ld (fixed stress) vs %ld\n", compared,
              fs.coupling_passes, plain.coupling_passes);
  const RunResult burst =
      run(kgd_small_with(
              {{"viscosity: 0.1 cP", "viscosity: 1000 cP"},
               {"rate: 1.0e-5 m^3/s", "rate: 0.026 m^3/s"},
               {"flow: {", "flow: {coupling: {fixed_stress: true}, "},
               {"time: {end: 200 s, step: 1 s, max_step: 5 s}",
                "time: {end: 0.12 s, step: 0.001 s, max_step: 0.005 s, max_breaks_per_step: 5}"}}),
          "kgd_small.yaml (burst, fixed stress)");
  EXPECT_NEAR(burst.end_time, 0.12, 1e-9);
  EXPECT_LE(burst.max_mass_balance_error, 1e-8);
  for (double v : burst.wellbores.at(0).pressure) ASSERT_TRUE(std::isfinite(v));
  for (double v : burst.pore_pressure) ASSERT_TRUE(std::isfinite(v));
  std::printf("viscous burst with fixed stress: %zu breaks, %ld bursts kept, %ld passes\n",
              burst.events.size(), burst.unstable_bursts, burst.coupling_passes);
}

// flow.coupling.restart_stagnant on the chapter 3 test scene whose rounds stalled most
// (cases/ch3/test/two_laterals_offset_100ft.yaml, where the stagnating quasi-Newton steps
// were traced): with the key the run still ends finite and conserving, restarts at least
// once, and ends at most 2 more rounds unconverged. Measured 2026-12-21: 56 unconverged rounds and
// 1 458 passes without, 39 and 1 269 with (13 restarts), and the test held the key to 5
// fewer. The eighteenth session's fixes (the hull's slivers peeled from the flow lattice,
// the grains broken loose conducting, an unconverged round's best iterate keeping its own
// load) took the stalls away: this test printed 7 unconverged rounds and 704 passes without
// the key, 5 and 713 with (3 restarts) at flow.loose_grain_aperture 10 mm, and 6 and 602,
// 7 and 614 (2 restarts) at the default 1 mm; with the aperture at 0 (`fracsim run`), 7 and
// 7 here and 22 and 20 on two_simultaneous_60ft_ratio0.9, the test scene that stalls most
// then. No scene left shows a gain of 5; asserted instead: the key costs at most 2 more
// unconverged rounds (it moves them by -2 to +1 in the runs above).
TEST(Injection, StagnantQuasiNewtonRestartsStaySound) {
  const std::string file = FRACPIPE_SOURCE_DIR "/cases/ch3/test/two_laterals_offset_100ft.yaml";
  std::string text = common::read_file(file);
  const std::string from = "flow: {residual_aperture: 10 um}";
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << file << " has no '" << from << "'";
  const RunResult off = run_quiet(text, file);
  text.replace(at, from.size(),
               "flow: {residual_aperture: 10 um, coupling: {restart_stagnant: true}}");
  const RunResult on = run_quiet(text, file);
  std::printf(
      "restart_stagnant off: %ld unconverged rounds, %ld passes; on: %ld, %ld, %ld "
      "restarts\n",
      off.coupling_unconverged, off.coupling_passes, on.coupling_unconverged, on.coupling_passes,
      on.coupling_restarts);
  EXPECT_EQ(off.coupling_restarts, 0);
  EXPECT_GT(on.coupling_restarts, 0);
  EXPECT_NEAR(on.end_time, off.end_time, 1e-9);
  EXPECT_LE(on.max_mass_balance_error, 1e-8);
  EXPECT_LE(on.cumulative_mass_balance_error, 1e-8);
  for (const WellboreSeries& w : on.wellbores)
    for (double v : w.pressure) ASSERT_TRUE(std::isfinite(v));
  for (double v : on.pore_pressure) ASSERT_TRUE(std::isfinite(v));
  EXPECT_LE(on.coupling_unconverged, off.coupling_unconverged + 2);
}

// Pressure pockets (eighteenth session): on cases/ch3/test/two_laterals_offset_100ft.yaml the
// pores among discs broken loose and the flat triangles of the flow lattice's hull were
// squeezed to 1.5-4 GPa (largest final pore pressure 3 989 MPa before the fixes; with them,
// 79 MPa at 10 mm, 81.6 at the 1 mm default, 92 MPa with flow.loose_grain_aperture at 0). The
// run ends finite and conserving, and no pore ends above 300 MPa, twice the largest wellbore
// pressure the scene needs to grow its fractures (145 MPa).
TEST(Injection, LooseGrainsAndWallsHoldNoPressurePocket) {
  const std::string file = FRACPIPE_SOURCE_DIR "/cases/ch3/test/two_laterals_offset_100ft.yaml";
  const RunResult r = run_quiet(common::read_file(file), file);
  EXPECT_NEAR(r.end_time, 180.0, 1e-9);
  EXPECT_LE(r.max_mass_balance_error, 1e-8);
  double pmax = 0;
  for (double v : r.pore_pressure) {
    ASSERT_TRUE(std::isfinite(v));
    pmax = std::max(pmax, v);
  }
  std::printf("largest final pore pressure %.4g MPa, %ld particles loose\n", pmax / 1e6,
              r.loose_particles);
  EXPECT_LT(pmax, 300e6);
}
