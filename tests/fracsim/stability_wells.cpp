// Wells, clusters and stages (DESIGN 3.5) in hard cases: every run ends without NaN, every
// step conserves fluid to round-off (1e-8), the volumes the clusters took add up to what
// was pumped, and a cluster takes fluid only while its stage pumps. Cases: the quickstart
// (two clusters, one stage), two sequential stages with fixed and with free shut-in, an
// open-hole well, a 1e12 fracture/matrix conductance contrast (1 nD matrix), S_hmin/S_Hmax =
// 0.98, an 800 cP fluid and particles boxed in by open cracks (no bonds left), on a ~3 000-
// particle block.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>

#include "common/fs.hpp"
#include "fracsim/run.hpp"

using namespace fracsim;

namespace {

RunResult run_text(const std::string& text, const std::string& name) {
  Scene s = parse_scene(text, name);
  RunOptions o;
  o.cache_dir = "-";
  o.quiet = true;
  return simulate(s, o);
}

// A 10 m x 10 m block with a well along x at y = 2 m and clusters at x = 3.5 and 6.5 m.
std::string block(const std::string& stress, const std::string& fluid, const std::string& perm,
                  const std::string& completion, const std::string& stages,
                  const std::string& cluster_stages, const std::string& shut_in,
                  const std::string& end) {
  return "seed: 3\n"
         "domain: {width: 10 m, height: 10 m, thickness: 1 m}\n"
         "particles: {r_min: 0.08 m, r_max: 0.12 m}\n"
         "rock: {youngs_modulus: 40 GPa, poisson_ratio: 0.2, permeability: " +
         perm +
         ", porosity: 0.1,\n"
         "       critical_strain: {mean: 3.0e-4, sd: 3.0e-5},\n"
         "       critical_rotation: {mean: 0.005 rad, sd: 0.0005 rad}}\n"
         "stress: " +
         stress + "\nfluid: {viscosity: " + fluid +
         "}\n"
         "flow: {residual_aperture: 10 um}\n"
         "wells:\n"
         "  - name: W\n"
         "    from: [1.5 m, 2 m]\n"
         "    to: [8.5 m, 2 m]\n"
         "    completion: " +
         completion +
         "\n"
         "    perforation_length: 1.5 m\n"
         "    shut_in: " +
         shut_in +
         "\n"
         "    clusters:\n"
         "      - {at: [3.5 m, 2 m], stage: " +
         cluster_stages.substr(0, 1) +
         "}\n"
         "      - {at: [6.5 m, 2 m], stage: " +
         cluster_stages.substr(1, 1) + "}\n    stages:\n" + stages + "time: {end: " + end +
         ", step: 0.1 s, max_step: 1 s}\n"
         "output: {snapshot_every: 0}\n";
}

const std::string kOneStage = "      - {start: 0 s, end: 30 s, rate: 2.0e-4 m^3/s}\n";
const std::string kTwoStages =
    "      - {start: 0 s, end: 15 s, rate: 2.0e-4 m^3/s}\n"
    "      - {start: 15 s, end: 30 s, rate: 2.0e-4 m^3/s}\n";
const std::string kStress = "{s_hmin: 5 MPa, s_hmax: 8 MPa}";

// The checks every run owes.
void expect_sound(const RunResult& r, const char* what, bool clusters_take_all = true) {
  ASSERT_FALSE(r.wellbores.empty()) << what;
  const WellboreSeries& w = r.wellbores.back();
  ASSERT_FALSE(w.pressure.empty()) << what;
  for (double v : w.pressure) ASSERT_TRUE(std::isfinite(v)) << what;
  for (double v : r.pore_pressure) ASSERT_TRUE(std::isfinite(v)) << what;
  for (int k = 0; k < r.u.size(); ++k) ASSERT_TRUE(std::isfinite(r.u[k])) << what;
  EXPECT_LE(r.max_mass_balance_error, 1e-8) << what;
  EXPECT_LE(r.cumulative_mass_balance_error, 1e-8) << what;
  // The clusters together took what was pumped (the wellbore has no storage of its own);
  // an open-hole wall takes a share too.
  double taken = 0;
  for (std::size_t c = 0; c < w.cluster_rate.size(); ++c)
    for (std::size_t k = 0; k < w.time.size(); ++k)
      taken += w.cluster_rate[c][k] * (w.time[k] - (k ? w.time[k - 1] : 0.0));
  if (clusters_take_all)
    EXPECT_NEAR(taken, w.injected, 1e-9 * w.injected) << what;
  else  // the open-hole wall is linked to the wellbore too and takes a share (measured 37%;
        // 67% with the fixed-stress coupling, 2026-12-21)
    EXPECT_LT(taken, 0.99 * w.injected) << what;
  const double peak = *std::max_element(w.pressure.begin(), w.pressure.end());
  std::printf(
      "%-22s %5zu particles, %3zu breaks, %3ld steps (%ld cuts), peak %.4g MPa, final %.4g "
      "MPa, mass balance %.1e, clusters took",
      what, r.packing.size(), r.events.size(), r.flow_steps, r.time_step_cuts, peak / 1e6,
      w.pressure.back() / 1e6, r.max_mass_balance_error);
  for (std::size_t c = 0; c < w.cluster_rate.size(); ++c) {
    double v = 0;
    for (std::size_t k = 0; k < w.time.size(); ++k)
      v += w.cluster_rate[c][k] * (w.time[k] - (k ? w.time[k - 1] : 0.0));
    std::printf(" %.3g", v / w.injected);
  }
  std::printf(" of %.3g m3\n", w.injected);
}

// A 4 m x 4 m block, one cemented well along x at height `y` from 0.5 to 3.5 m with one
// cluster at x = 2 m (notch `perforation` long), 60 s of pumping; no `time:` line.
std::string small_well_scene(const std::string& y, const std::string& perforation) {
  return "seed: 3\n"
         "domain: {width: 4 m, height: 4 m, thickness: 1 m}\n"
         "particles: {r_min: 0.08 m, r_max: 0.12 m}\n"
         "rock: {youngs_modulus: 40 GPa, poisson_ratio: 0.2, permeability: 100 nD, porosity: 0.1,\n"
         "       critical_strain: {mean: 3.0e-4, sd: 3.0e-5},\n"
         "       critical_rotation: {mean: 0.005 rad, sd: 0.0005 rad}}\n"
         "stress: {s_hmin: 5 MPa, s_hmax: 8 MPa}\n"
         "fluid: {viscosity: 10 cP}\n"
         "flow: {residual_aperture: 10 um}\n"
         "wells:\n"
         "  - name: W\n"
         "    from: [0.5 m, " +
         y +
         "]\n"
         "    to: [3.5 m, " +
         y +
         "]\n"
         "    completion: cemented\n"
         "    perforation_length: " +
         perforation +
         "\n"
         "    clusters:\n"
         "      - {at: [2 m, " +
         y +
         "]}\n"
         "    stages:\n"
         "      - {start: 0 s, end: 60 s, rate: 1.0e-4 m^3/s}\n"
         "output: {snapshot_every: 0}\n";
}

}  // namespace

TEST(Wells, QuickstartBreaksDownAndSplitsTheRate) {
  const std::string text = common::read_file(FRACPIPE_SOURCE_DIR "/cases/quickstart.yaml");
  const RunResult r = run_text(text, "quickstart.yaml");
  expect_sound(r, "quickstart");
  const WellboreSeries& w = r.wellbores.at(0);
  ASSERT_EQ(w.cluster_rate.size(), 2u);
  const auto peak = std::max_element(w.pressure.begin(), w.pressure.end());
  EXPECT_LT(peak - w.pressure.begin(), static_cast<long>(w.pressure.size()) - 1);
  // Breakdown: the pressure falls after the peak (measured 0.76 of it at the end, 0.64 with
  // the fixed-stress coupling of 2026-12-21, 22.2 to 14.1 MPa; before the
  // coupling had Aitken acceleration it collapsed to 0.22 with unconverged iterations).
  EXPECT_LT(w.pressure.back(), 0.9 * *peak);
  EXPECT_GT(r.events.size(), 10u);
  const auto& fr = r.summary.at("fractures");
  ASSERT_EQ(fr.size(), 2u);
  long broken = 0;
  for (const auto& f : fr) broken += f.at("broken_bonds").get<long>();
  EXPECT_GT(broken, 10);
}

TEST(Wells, SequentialStagesFixedAndFree) {
  for (const char* shut : {"fixed", "free"}) {
    const RunResult r = run_text(
        block(kStress, "10 cP", "100 nD", "cemented", kTwoStages, "01", shut, "30 s"), shut);
    expect_sound(r, shut);
    const WellboreSeries& w = r.wellbores.at(0);
    // Stage 0 feeds cluster 0 only until 15 s, stage 1 cluster 1 only after.
    for (std::size_t k = 0; k < w.time.size(); ++k) {
      if (w.time[k] <= 15 + 1e-9)
        EXPECT_EQ(w.cluster_rate[1][k], 0.0) << shut << " t = " << w.time[k];
      else
        EXPECT_EQ(w.cluster_rate[0][k], 0.0) << shut << " t = " << w.time[k];
    }
    const bool has_15 =
        std::any_of(w.time.begin(), w.time.end(), [](double t) { return std::abs(t - 15) < 1e-9; });
    EXPECT_TRUE(has_15) << "the steps land on the stage change";
  }
}

TEST(Wells, OpenHoleWellLeaksThroughItsWall) {
  const RunResult r = run_text(
      block(kStress, "10 cP", "100 nD", "open_hole", kOneStage, "00", "free", "30 s"), "open");
  expect_sound(r, "open hole", false);
}

TEST(Wells, ExtremeContrastStressRatioAndViscosity) {
  const RunResult a = run_text(
      block(kStress, "10 cP", "1 nD", "cemented", kOneStage, "00", "free", "30 s"), "contrast");
  expect_sound(a, "1 nD matrix");
  const RunResult b = run_text(block("{s_hmin: 7.84 MPa, s_hmax: 8 MPa}", "10 cP", "100 nD",
                                     "cemented", kOneStage, "00", "free", "30 s"),
                               "ratio");
  expect_sound(b, "S_hmin/S_Hmax 0.98");
  const RunResult c = run_text(
      block(kStress, "800 cP", "100 nD", "cemented", kOneStage, "00", "free", "30 s"), "visc");
  expect_sound(c, "800 cP");
}

// A particle that loses all its bonds: four pre-existing open cracks box in a 0.3 m square
// 0.6 m above the first cluster, on the path its fracture takes, so the discs inside float
// free (held only by the weak anchor springs and contacts) while fluid reaches them. The run
// owes the same soundness; the test first checks the scene really isolates a particle.
TEST(Wells, ParticleWithoutBondsStaysSound) {
  std::string text = block(kStress, "10 cP", "100 nD", "cemented", kOneStage, "00", "free", "30 s");
  text +=
      "cracks:\n"
      "  - {center: [3.5 m, 2.45 m], length: 0.4 m}\n"
      "  - {center: [3.5 m, 2.75 m], length: 0.4 m}\n"
      "  - {center: [3.35 m, 2.6 m], length: 0.4 m, angle: 90 deg}\n"
      "  - {center: [3.65 m, 2.6 m], length: 0.4 m, angle: 90 deg}\n";
  const RunResult r = run_text(text, "island");
  std::vector<int> intact(r.packing.size(), 0);
  for (std::size_t b = 0; b < r.packing.bonds.size(); ++b)
    if (r.bond_state[b] == BondState::kIntact) {
      ++intact[r.packing.bonds[b].i];
      ++intact[r.packing.bonds[b].j];
    }
  int isolated = 0;
  for (std::size_t i = 0; i < r.packing.size(); ++i)
    if (intact[i] == 0 && std::abs(r.packing.x[i] - 3.5) < 0.15 &&
        std::abs(r.packing.y[i] - 2.6) < 0.15)
      ++isolated;
  std::printf("particles without bonds inside the box: %d\n", isolated);
  ASSERT_GE(isolated, 1);
  // They are pieces broken loose: no fluid force on them (else only the weak anchor
  // springs would hold them against the fluid's push).
  EXPECT_GE(r.loose_particles, isolated);
  expect_sound(r, "bondless particle");
}

// Limited entry's limit (rate_split: equal): each cluster takes half the rate, to round-off,
// whatever its fracture does; the run owes the same soundness and says so in its effects.
TEST(Wells, EqualRateSplitGivesEachClusterItsShare) {
  const RunResult r = run_text(block(kStress, "10 cP", "100 nD", "cemented\n    rate_split: equal",
                                     kOneStage, "00", "free", "30 s"),
                               "equal");
  expect_sound(r, "equal split");
  const WellboreSeries& w = r.wellbores.back();
  ASSERT_EQ(w.cluster_rate.size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    double v = 0;
    for (std::size_t k = 0; k < w.time.size(); ++k)
      v += w.cluster_rate[c][k] * (w.time[k] - (k ? w.time[k - 1] : 0.0));
    EXPECT_NEAR(v, 0.5 * w.injected, 1e-9 * w.injected) << "cluster " << c;
  }
  EXPECT_NE(std::find(r.effects.begin(), r.effects.end(), "equal_rate_split"), r.effects.end());
}

// Same seed, same result: two runs of the same coupled scene agree bit for bit (the solver
// chooses between factor updates and refactorisation by counts, not timings).
TEST(Wells, SameSceneSameBits) {
  const std::string text =
      block(kStress, "10 cP", "100 nD", "cemented", kOneStage, "00", "free", "20 s");
  const RunResult a = run_text(text, "a"), b = run_text(text, "b");
  ASSERT_EQ(a.u.size(), b.u.size());
  for (int k = 0; k < a.u.size(); ++k) ASSERT_EQ(a.u[k], b.u[k]) << k;
  ASSERT_EQ(a.pore_pressure, b.pore_pressure);
  ASSERT_EQ(a.wellbores.at(0).pressure, b.wellbores.at(0).pressure);
  ASSERT_EQ(a.events.size(), b.events.size());
}

// A fracture that reaches the container ends the run there when the scene asks
// (time.stop_at_boundary): the run must end early, say why, and be sound up to there. The
// walls hold the far-field stress by imposed displacements, and on the 21 000-disc
// six-cluster scene a wall disc cut loose was pushed 191 m into the fracture. With the key
// off (the default) this small scene runs on to its end time.
TEST(Wells, FractureAtTheContainerEndsTheRun) {
  const std::string scene = small_well_scene("1 m", "0.6 m");
  const RunResult r =
      run_text(scene + "time: {end: 60 s, step: 0.1 s, max_step: 1 s, stop_at_boundary: true}\n",
               "wall.yaml");
  expect_sound(r, "fracture at the container");
  EXPECT_LT(r.end_time, 60.0);
  EXPECT_NE(r.stop_reason.find("reached the container"), std::string::npos) << r.stop_reason;
  // Some broken bond touches the container (within r_max of an edge, as the rule says).
  bool at_edge = false;
  for (std::size_t b = 0; b < r.bond_state.size(); ++b) {
    if (r.bond_state[b] != BondState::kBroken) continue;
    for (int i : {r.packing.bonds[b].i, r.packing.bonds[b].j}) {
      const double x = r.packing.x[i], y = r.packing.y[i], rr = r.packing.r[i];
      at_edge |= x - rr < 0.12 || x + rr > 3.88 || y - rr < 0.12 || y + rr > 3.88;
    }
  }
  EXPECT_TRUE(at_edge);
  const RunResult on =
      run_text(scene + "time: {end: 60 s, step: 0.1 s, max_step: 1 s}\n", "wall_on.yaml");
  expect_sound(on, "fracture at the container, run on");
  EXPECT_DOUBLE_EQ(on.end_time, 60.0);
  EXPECT_TRUE(on.stop_reason.empty());
}

// The seed's chapter 3 wells lie at the bottom of the domain, the wall their symmetry
// plane: the perforation notch leaves the domain through that wall, the well's particles
// are the wellbore, not the container, and the fracture grows up into the rock until it
// reaches the far wall.
TEST(Wells, WellAlongTheBottomWallFracturesUpward) {
  const std::string scene =
      small_well_scene("0.12 m", "0.8 m") +
      "time: {end: 60 s, step: 0.1 s, max_step: 1 s, stop_at_boundary: true}\n";
  const RunResult r = run_text(scene, "bottom.yaml");
  expect_sound(r, "well along the bottom wall");
  const auto& fr = r.summary.at("fractures");
  ASSERT_EQ(fr.size(), 1u);
  EXPECT_GT(fr[0].at("broken_bonds").get<long>(), 5);
  // Up into the rock: the tip at least a quarter of the domain above the well (a run that
  // stopped on the well's own wall would end with the notch alone, 0.4 m high).
  EXPECT_GT(fr[0].at("tip_m")[1].get<double>(), 1.0) << r.stop_reason;
  // The cement holds: no bond of a wellbore particle (within r_max = 0.12 m of the line)
  // broke; the fluid left the well through the perforation only.
  long well_breaks = 0;
  for (std::size_t b = 0; b < r.bond_state.size(); ++b) {
    if (r.bond_state[b] != BondState::kBroken) continue;
    for (int i : {r.packing.bonds[b].i, r.packing.bonds[b].j})
      well_breaks +=
          r.packing.x[i] >= 0.5 && r.packing.x[i] <= 3.5 && std::abs(r.packing.y[i] - 0.12) <= 0.12;
  }
  EXPECT_EQ(well_breaks, 0);
  // Both ends of the notch outside the domain is still an error.
  std::string bad = scene;
  bad.replace(bad.find("perforation_length: 0.8 m"), 25, "perforation_length: 9 m");
  EXPECT_THROW(parse_scene(bad, "bad.yaml"), common::InputError);
}

// A rock that cannot carry its in-situ stress everywhere (S_Hmax = 40 MPa against S_hmin =
// 5 MPa, bonds of critical strain 3e-4 in a 40 GPa rock): the bonds that stress alone takes
// past the criterion break as the rock settles at t = 0, before pumping, and the run then
// pumps from that equilibrium to its end, sound and conserving (measured: 4 bonds past the
// criterion, worst failure index 1.39, 4 settling breaks, balance 7.8e-14). At 8 MPa, as
// the other tests here, nothing settles and the effect is absent.
TEST(Wells, RockSettlesUnderItsInSituStressBeforePumping) {
  std::string scene = small_well_scene("0.12 m", "0.8 m") +
                      "time: {end: 5 s, step: 0.1 s, max_step: 1 s, stop_at_boundary: true}\n";
  const RunResult calm = run_text(scene, "calm.yaml");
  expect_sound(calm, "in-situ 5 x 8 MPa");
  EXPECT_EQ(calm.in_situ_breaks, 0);
  EXPECT_EQ(calm.summary.at("in_situ_breaks").get<long>(), 0);
  auto has = [](const RunResult& r, const char* e) {
    return std::find(r.effects.begin(), r.effects.end(), e) != r.effects.end();
  };
  EXPECT_FALSE(has(calm, "in_situ_settling"));
  scene.replace(scene.find("s_hmax: 8 MPa"), 13, "s_hmax: 40 MPa");
  const RunResult r = run_text(scene, "settle.yaml");
  expect_sound(r, "in-situ 5 x 40 MPa");
  EXPECT_GT(r.in_situ_overstressed_bonds, 0);
  EXPECT_GE(r.in_situ_breaks, r.in_situ_overstressed_bonds);
  EXPECT_TRUE(has(r, "in_situ_settling"));
  EXPECT_EQ(r.summary.at("in_situ_breaks").get<long>(), r.in_situ_breaks);
  EXPECT_EQ(r.summary.at("in_situ_overstressed_bonds").get<long>(), r.in_situ_overstressed_bonds);
  long at_zero = 0;
  for (const Event& e : r.events) at_zero += e.time == 0.0;
  EXPECT_EQ(at_zero, r.in_situ_breaks);  // the catalogue holds them at t = 0
  EXPECT_DOUBLE_EQ(r.end_time, 5.0) << r.stop_reason;
}
