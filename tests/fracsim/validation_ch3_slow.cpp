// Chapter 3 trends (seed section 3.1.1, Table 3.1; issue 3's validation): two clusters
// pumped together from a well at the bottom of the domain, rate split equally. The seed:
// at S_hmin/S_Hmax = 0.9 the two fractures deviate away from each other more than at 0.5
// (a weaker far-field anisotropy lets the stress shadow turn them), and less as the
// spacing grows from 40 to 80 ft (the shadow decays with distance).
//
// Resolution: cases/ch3/full/ with the radii doubled (0.8-1.2 ft, 10 303 discs; the
// dissertation's 0.4-0.6 ft takes 13 minutes to hours per scene here, docs/benchmarks.md
// section 5), the well moved with the bottom row. Slow: the two-cluster test runs 30
// scenes, about an hour on one core (the 12 runs of seeds 14 and 15 below took 12 minutes
// two at a time, the 18 of seeds 11-13 2 067 s summed); the other two 10 runs each over the
// same five packings (500 s and 1 064 s summed with the fixed-stress coupling, 2026-12-21).
//
// Measure: each fracture's tip deviation from S_Hmax (the line from its cluster to its
// farthest tip, cases/ch3/trends.py), signed + when the tip moved away from the other
// cluster. Per scene and seed the pair's mean |deviation|, i.e. how far the stress shadow
// turned the fractures; per scene the median over five packings (seeds 11-15). One
// seed per point was not enough: the pattern is near-chaotic (one fracture of 40 ft / 0.9
// gave +18.0, +4.5 and -17.9 deg under three round-off-level changes of the code, and at
// times a single fracture turns 30-90 deg off S_Hmax, toward or away from the other), so the
// single-seed test passed and failed from one commit to the next; three seeds (the test
// until 2026-12-18) left medians that one more packing moves by 10-20 deg, so five were
// chosen before the two new ones were run. The sign is printed, not asserted.
// Thresholds: 0.9 must exceed 0.5 by 5 deg, the size of the 0.5 runs' own deviation (2-5
// deg: lattice noise, the anisotropy holds them straight); the spacing trend as a plain
// decrease.
//
// MEASURED 2026-12-18, fourth session (`cases/ch3/seeds.py OUT --seeds 11,12,13,14,15
// --jobs 2`, the same scenes and seeds through `fracsim run`; seeds 11-13 with the binary of
// 5e4f4e0, 14-15 with that of 0dabeed: the numerics of the default, flow.voids_stay_open
// false), mean |deviation| per seed 11 / 12 / 13 / 14 / 15 and the median, deg:
//   40 ft  0.5:  2.8 /  7.0 /  1.7 /  2.4 /  7.0 -> 2.8
//          0.9:  6.3 / 18.6 /  8.9 / 41.0 / 31.7 -> 18.6
//   60 ft  0.5:  2.7 /  3.9 /  1.6 / 21.2 /  2.9 -> 2.9
//          0.9:  4.8 /  8.4 / 60.2 / 30.0 / 31.9 -> 30.0
//   80 ft  0.5: 43.3 /  4.9 /  1.4 /  3.5 /  4.8 -> 4.8
//          0.9:  5.0 / 16.6 /  6.7 / 47.2 /  4.4 -> 6.7
// So 0.9 deviates more than 0.5 at every spacing, by 15.8, 27.1 and 1.9 deg: the 5 deg
// margin holds at 40 and 60 ft and FAILS AT 80 FT; the spacing trend at 0.9 FAILS from 40
// to 60 ft (18.6 < 30.0) and holds from 60 to 80 ft. Both left failing, not loosened. With
// flow.voids_stay_open true (774721a) the medians were 2.7 / 19.2, 5.3 / 8.2, 1.4 / 6.5:
// the margin failed at 60 ft instead and the spacing trend held. Which assertion fails
// moves with round-off-level changes because single runs stray by tens of degrees (at 0.9
// the signed deviations run from -87 to +85 deg, not consistently away from each other; the
// median of the pair means +17.2, -7.8, +6.7 deg at 40, 60, 80 ft): at 10 303 discs the
// stress shadow's repulsion and its decay with spacing are near the scatter of the paths;
// what is robust is that the weaker anisotropy lets the fractures turn. With three seeds
// (11-13) the medians were 2.8 / 8.9, 2.7 / 8.4, 4.9 / 6.7 and only the 80 ft margin failed.
// Remeasured 2026-12-18, fifth session, after fractures follow wet voids (c58eeb0, same
// command): all 30 values as above, to the 0.1 deg printed.
// Remeasured 2026-12-18, seventh session, after the closing flow solve and the best-iterate
// ending (758f073's code, same command): medians 0.5 / 0.9 at 40 ft 4.7 / 17.8, 60 ft 5.0 /
// 8.0, 80 ft 1.9 / 6.0: the margin FAILS AT 60 AND 80 FT (3.0, 4.1 deg), the spacing trend
// holds (table in cases/ch3/README.md).
// Remeasured 2026-12-20, eighth session, with the 4 ft intact margin of the full scenes
// (c0a84d2's code, same command with --timeout 600; 30 runs, 3 969 s of runs, none timed
// out): medians 0.5 / 0.9 at 40 ft 4.7 / 16.9, 60 ft 3.5 / 5.9, 80 ft 3.2 / 7.5: the margin
// FAILS AT 60 AND 80 FT (2.4, 4.3 deg) and the spacing trend FAILS FROM 60 TO 80 FT (5.9 <
// 7.5); 40 ft holds both (table in cases/ch3/README.md).
// Remeasured 2026-12-21, ninth session, with the fixed-stress coupling, now the default (the
// binary of d217832, same command with --flow "coupling={fixed_stress: true}"; 30 runs,
// 3 428 s): medians 0.5 / 0.9 at 40 ft 5.3 / 18.6, 60 ft 5.3 / 7.0, 80 ft 4.1 / 7.7: the
// margin FAILS AT 60 AND 80 FT (1.7, 3.6 deg) and the spacing trend FAILS FROM 60 TO 80 FT
// (7.0 < 7.7); 40 ft holds both: the same failures as before (table in cases/ch3/README.md).
// Remeasured 2026-12-21, thirteenth session, with the liquid cavitating (`fluid.cavitation`,
// now the default; befe9cf's tree, `ctest -L slow -R TwoSimultaneous -V`, 1 575 s beside a
// full-resolution run and a CI run): medians 0.5 / 0.9 at 40 ft 3.9 / 18.2, 60 ft 3.7 / 9.3,
// 80 ft 2.8 / 8.0: PASSES, the margin by 14.3, 5.6 and 5.2 deg and the spacing trend 18.2 >
// 9.3 > 8.0. Thin margins at 60 and 80 ft: per seed 11-15 the 0.9 values are 9.8, 5.0, 5.4,
// 9.3, 11.0 (60 ft) and 5.9, 10.9, 8.0, 10.9, 6.2 (80 ft). The signed deviations still turn
// either way (toward and away), so this is the anisotropy effect more than the repulsion.
// Single-seed history (seed 11): passed at 40 and 60 ft and failed at 80 ft on 2026-12-17;
// failed at every spacing after the loose-piece tether and burst rule (2026-12-18).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <regex>
#include <string>
#include <utility>
#include <vector>

#include "common/fs.hpp"
#include "fracsim/run.hpp"

using namespace fracsim;

namespace {

std::string half_resolution(std::string text) {
  text = std::regex_replace(text, std::regex(R"(r_min: 0\.4 ft, r_max: 0\.6 ft)"),
                            "r_min: 0.8 ft, r_max: 1.2 ft");
  return std::regex_replace(text, std::regex(R"(, 0\.6 ft\])"), ", 1.2 ft]");
}

// The scene at the test's resolution; seed 0 keeps the scene's own (11).
RunResult run_scene(const std::string& name, long seed = 0) {
  const std::string path = FRACPIPE_SOURCE_DIR "/cases/ch3/full/" + name + ".yaml";
  std::string text = half_resolution(common::read_file(path));
  if (seed > 0)
    text = std::regex_replace(text, std::regex(R"((^|\n)seed: [0-9]+)"),
                              "$1seed: " + std::to_string(seed));
  Scene s = parse_scene(text, name + ".yaml");
  if (seed > 0) {
    EXPECT_EQ(s.seed, seed) << name;
  }
  RunOptions o;
  o.cache_dir = "-";
  o.quiet = true;
  RunResult r = simulate(s, o);
  EXPECT_LE(r.max_mass_balance_error, 1e-8) << name;
  return r;
}

// The pair's mean |deviation| (deg); prints each fracture's signed one.
double mean_abs_deviation_deg(const std::string& name, long seed) {
  const RunResult r = run_scene(name, seed);
  const auto& fr = r.summary.at("fractures");
  EXPECT_EQ(fr.size(), 2u) << name;
  if (fr.size() != 2) return NAN;
  double sum = 0;
  for (int k = 0; k < 2; ++k) {
    const auto& f = fr[k];
    const double sx = f.at("source_m")[0], sy = f.at("source_m")[1];
    const double dx = f.at("tip_m")[0].get<double>() - sx, dy = f.at("tip_m")[1].get<double>() - sy;
    const double other_x = fr[1 - k].at("source_m")[0];
    const double ang = std::atan2(std::abs(dx), std::abs(dy)) * 180 / M_PI;
    const double away = dx * (sx - other_x) > 0 ? ang : -ang;
    std::printf(
        "%s seed %ld: fracture %d length %.1f m, %ld bonds, tip deviation %+.1f deg (+ away)\n",
        name.c_str(), seed, k, f.at("length_m").get<double>(), f.at("broken_bonds").get<long>(),
        away);
    sum += std::abs(away);
  }
  std::printf("%s seed %ld: mean |deviation| %.1f deg, end t = %.1f s (%s)\n", name.c_str(), seed,
              sum / 2, r.end_time, r.stop_reason.c_str());
  return sum / 2;
}

// The packings of the two-cluster trend: each run is one sample of a near-chaotic pattern.
constexpr long kSeeds[] = {11, 12, 13, 14, 15};

// The median of measure(seed) over kSeeds, leaving out NaN (a run without two fractures,
// already an EXPECT failure); NaN, and a failure, if no seed gave a value.
template <class Measure>
double median_over_seeds(const std::string& name, Measure measure) {
  std::vector<double> v;
  for (long seed : kSeeds)
    if (const double d = measure(seed); std::isfinite(d)) v.push_back(d);
  EXPECT_FALSE(v.empty()) << name << ": no seed gave two fractures";
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  std::printf("%s: median over %zu seeds %.2f\n", name.c_str(), v.size(), v[v.size() / 2]);
  return v[v.size() / 2];
}

}  // namespace

TEST(Ch3, TwoSimultaneousFracturesDeviateMoreAtLowAnisotropyAndCloseSpacing) {
  // spacing -> ratio -> the median over the seeds of the pair's mean |deviation|
  std::map<int, std::map<double, double>> dev;
  for (int spacing : {40, 60, 80})
    for (double ratio : {0.5, 0.9}) {
      const std::string name = "two_simultaneous_" + std::to_string(spacing) + "ft_ratio" +
                               (ratio < 0.7 ? "0.5" : "0.9");
      dev[spacing][ratio] =
          median_over_seeds(name, [&](long seed) { return mean_abs_deviation_deg(name, seed); });
    }
  for (int spacing : {40, 60, 80})
    EXPECT_GT(dev[spacing][0.9], dev[spacing][0.5] + 5.0) << spacing << " ft";
  EXPECT_GT(dev[40][0.9], dev[60][0.9]);
  EXPECT_GT(dev[60][0.9], dev[80][0.9]);
}

// Seed section 3.1.4.1: at 80x the viscosity (800 cP against 10 cP) more of the six
// clusters initiate and the fractures are shorter (the viscous pressure drop along a
// fracture raises the wellbore pressure, so more perforations break down and the fluid
// is shared among more fractures). A cluster counts as initiated with at least 3 broken
// bonds (the notch is cut, not broken; 1-2 breaks at a perforation are its damage).
// MEASURED 2026-12-17 (seed 11, 10 303 discs): 10 cP 3 initiated, mean length 21.0 m;
// 800 cP 4 initiated, 15.2 m. Threshold: at least as many, and a shorter mean length.
// MEASURED 2026-12-18, fourth session (d8cf02f, this test alone): 10 cP 4 initiated,
// 15.1703 m; 800 cP 4 initiated, 15.1711 m: FAILS (not shorter), the 80x viscosity leaves
// the pattern unchanged to 1 mm in the mean length. With flow.voids_stay_open true: 3 and 3
// clusters, 18.5 and 22.5 m (fails too).
// WHY (2026-12-18, fifth session, `cases/ch3/viscosity.py`, table in cases/ch3/README.md):
// with the lattice's K_Ic at this resolution (19.9 MPa m^0.5) 800 cP gives K_m 1.5-2.3 and
// a viscous loss of 1.1 MPa at the wellbore, while a perforation breaks down about 28 MPa
// above the pressure a running fracture holds; the pattern changes only between 8 000 and
// 80 000 cP, where the loss makes up that excess. Left as the issue states it.
// MEASURED 2026-12-20, eighth session, with the 4 ft intact margin of the full scenes
// (c0a84d2's code; `cases/ch3/seeds.py OUT --seeds 11 --scenes six_clusters_10cP`, and
// 800cP, the same scenes through `fracsim run`): 10 cP 4 initiated (3, 4, 228, 5 breaks),
// mean length 14.3 m (the main fracture 48.8 m); 800 cP 4 initiated (3, 16, 250, 5), 11.1 m
// (the main one 32.8 m): PASSES on this packing, by the main fracture's length. Since the
// fourth session's failure the closing flow solve, the best-iterate ending, the settling
// under the in-situ stress (1 break here) and the margin all changed the paths, so which of
// them made the difference is not known. Seeds 12 and 13 (same command): 2 / 24.5 m against
// 2 / 20.8 m, and 1 / 52.0 m against 4 / 18.4 m: passes on those packings too; seed 14 3 /
// 20.3 against 2 / 17.9 m fails on the count, seed 15 3 / 16.4 against 3 / 12.3 m passes.
// MEASURED 2026-12-21, ninth session, with the fixed-stress coupling (now the default;
// `cases/ch3/seeds.py OUT --seeds 11,12,13,14,15 --scenes "six_clusters_[18]"`, the binary
// of d217832 with `--flow "coupling={fixed_stress: true}"`), initiated / mean length per seed
// 11-15: 10 cP 4 / 13.5, 2 / 24.5, 1 / 45.2, 3 / 21.7, 3 / 16.4 m; 800 cP 3 / 15.8, 2 / 21.4,
// 3 / 12.2, 2 / 17.9, 3 / 16.4 m. Seed 11 alone now FAILS (3 < 4 clusters, longer), where it
// passed with the plain coupling; seeds 12 and 13 pass, 14 fails on the count, 15 on the
// length (equal to 0.1 m). So this test, like the two above, now takes the median over the
// five packings (chosen because single runs flip with round-off-level changes of the
// numerics, as seed 11 did here, not because of this outcome): medians 3 / 21.7 m against
// 3 / 16.4 m with the fixed stress, and 3 / 20.3 m against 3 / 17.9 m with the plain
// coupling (the same runs, the key off): the assertions hold on both. Thresholds as before:
// the median count at least as large (and above one), the median mean length shorter.
// Run alone 2026-12-21 (`--gtest_filter='*HighViscosity*'`, 780 s beside a CI run): PASSES,
// with the per-seed values above.
// Twelfth session (the binary of 6fd4b14: the carried pressure and the tether updates;
// `ctest -L slow -R HighViscosity -V`, 965 s beside a full-resolution run): 10 cP / 800 cP
// per seed 11-15, clusters / mean length (m): 4 / 13.5 and 3 / 15.8, 2 / 24.5 and 2 / 23.4,
// 1 / 45.2 and 3 / 12.2, 3 / 20.7 and 2 / 17.9, 3 / 16.4 and 3 / 16.4 -> medians 3 / 20.7
// and 3 / 16.4 m: PASSES.
// Thirteenth session (the liquid cavitating, the default since; befe9cf's tree, `ctest -L
// slow -R HighViscosity -V`, 549 s beside a CI run): PASSES, BUT ONLY JUST. Per seed 11-15,
// clusters / mean length, 10 cP: 3 / 15.7, 2 / 25.6, 1 / 50.8, 3 / 17.9, 3 / 16.4 m;
// 800 cP: 3 / 15.7, 2 / 24.5, 1 / 56.2, 3 / 17.9, 3 / 16.4 m. Medians 3 / 17.87 m for both
// (printed to the cm; the median run, seed 14, is shorter at 800 cP by less than that): three
// of the five packings give the same count and lengths to 0.1 m at both viscosities, as the
// fifth session's K_m analysis above expects at this resolution. Left as the issue states it.
TEST(Ch3, HighViscosityInitiatesMoreClustersWithShorterFractures) {
  auto count = [](const std::string& name, long seed) {
    const RunResult r = run_scene(name, seed);
    int initiated = 0;
    double mean_length = 0;
    for (const auto& f : r.summary.at("fractures"))
      if (f.at("broken_bonds").get<long>() >= 3) {
        ++initiated;
        mean_length += f.at("length_m").get<double>();
      }
    if (initiated > 0) mean_length /= initiated;
    std::printf("%s seed %ld: %d clusters initiated, mean length %.1f m\n", name.c_str(), seed,
                initiated, mean_length);
    return std::pair<double, double>(initiated, mean_length);
  };
  auto medians = [&](const std::string& name) {
    std::vector<double> n, len;
    for (long seed : kSeeds) {
      const auto [c, l] = count(name, seed);
      n.push_back(c);
      len.push_back(l);
    }
    std::sort(n.begin(), n.end());
    std::sort(len.begin(), len.end());
    std::printf("%s: median over %zu seeds %.0f clusters, mean length %.2f m\n", name.c_str(),
                n.size(), n[n.size() / 2], len[len.size() / 2]);
    return std::pair<double, double>(n[n.size() / 2], len[len.size() / 2]);
  };
  const auto [low_n, low_len] = medians("six_clusters_10cP");
  const auto [high_n, high_len] = medians("six_clusters_800cP");
  EXPECT_GE(high_n, low_n);
  EXPECT_GT(high_n, 1);
  EXPECT_LT(high_len, low_len);
}

// Seed section 3.1.2: two clusters 30 ft apart pumped one after the other (right one
// first, 30 s shut-in between). A free (fluid-filled) first fracture lets the second one
// turn toward it, a fixed (propped) one holds it off. Measure: the horizontal distance
// from the second fracture's tip to the first cluster, its median over the packings of
// kSeeds (as the two-cluster test: single runs are samples of a near-chaotic path).
// Threshold: free closer by at least 2 m (5 r_max at this resolution; the clusters are
// 9.1 m apart).
// MEASURED 2026-12-17 (seed 11 alone, 10 303 discs): fixed 20.76 m (second fracture 17.8 m
// long, 74 deg off S_Hmax), free 4.66 m (7.8 m long, 38 deg toward the first): passed.
// MEASURED 2026-12-18, fifth session (seed 11 alone, the test as it was, c58eeb0): fixed
// 34.77, free 34.77 m: FAILED; in both the second fracture runs along the well to the
// side wall (tip at x = 0.3 m, 81.6 deg off S_Hmax), the old measure recomputed from
// result.h5 gives the same tips. Then `cases/ch3/seeds.py OUT --seeds 11,12,13,14,15
// --scenes two_sequential` (same binary), fixed / free per seed 11-15, m: 34.8 / 34.8,
// 2.0 / 2.6, 7.3 / 19.8, 26.7 / 4.3, 21.7 / 14.3 -> medians 21.7 / 14.3: the median
// assertion holds by 7.4 m, but per packing free is closer in 2, farther in 2 and equal in
// 1: the treatment's effect is within the scatter of the paths at this resolution.
// MEASURED 2026-12-20, eighth session, with the 4 ft intact margin of the full scenes
// (c0a84d2's code, `cases/ch3/seeds.py OUT --seeds 11,12,13,14,15 --scenes two_sequential
// --timeout 900`), fixed / free per seed 11-15, m: 33.1 / 33.2, 2.0 / 2.4, 33.3 / 33.3,
// 26.7 / 5.5, 11.0 / 8.9 -> medians 26.7 / 8.9: PASSES by 15.8 m; per packing free is
// closer in 2, about equal in 3: in seeds 11 and 13 the second fracture runs along the well
// to the left wall's margin under both treatments (tips at x = 1.8-1.9 m, 78-88 deg off
// S_Hmax; seed 13's two runs end identical, at a burst there).
// MEASURED 2026-12-21, ninth session, with the fixed-stress coupling, now the default (the
// binary of d217832, same command with --flow "coupling={fixed_stress: true}"), fixed / free
// per seed 11-15, m: 20.8 / 4.7, 2.0 / 2.4, 0.7 / 24.8, 27.5 / 4.3, 9.2 / 9.2 -> medians
// 9.2 / 4.7: PASSES by 2.5 m; per packing free is closer in 2, farther in 2, equal in 1.
// Run alone 2026-12-21 (`--gtest_filter='*FreeTreatment*'`, 1 208 s beside a CI run and
// another slow test): PASSES, medians 9.24 / 4.66 m, the per-seed values above.
// Found 2026-12-21, eleventh session: seed 15 ends at t = 69.0 s under both treatments (a
// kept burst broke bonds at the container near the well's left end, bond 3 at (2.03, 0.28)
// m; 378 breaks), in the first stage, so its 9.2 / 9.2 m above measured the first stage's
// pair, not a second fracture. Such a run is now no sample (the median over the other
// four). Remeasured so (`cases/ch3/seeds.py OUT --seeds 11,12,13,14,15 --scenes
// two_sequential --jobs 1`, the binary of bbbbe30, whose default path is the ninth
// session's): fixed / free per seed 11-14, m: 20.8 / 4.7, 2.0 / 2.4, 0.7 / 24.8, 27.5 / 4.3
// -> medians (upper middle of four) 20.8 / 4.7: PASSES by 14.1 m. Run alone (`--gtest_filter=
// '*FreeTreatment*'`, 1 056 s beside two other runs): PASSES, medians 20.76 / 4.66 m.
// Twelfth session (the binary of 6fd4b14; `ctest -L slow -R FreeTreatment -V`, 1 739 s beside
// a CI run): seed 15 now pumps its second stage under both treatments; fixed / free per seed
// 11-15, m: 20.76 / 4.66, 2.01 / 2.39, 5.15 / 0.27, 26.68 / 4.82, 7.49 / 33.37 -> medians
// 7.49 / 4.66: PASSES by 2.83 m; per packing free is closer in 3, farther in 2.
// Thirteenth session (the liquid cavitating, the default since; befe9cf's tree, `ctest -L
// slow -R FreeTreatment -V`, 1 228 s beside a CI run): PASSES. Second tip to the first
// cluster, fixed / free per seed: 11 31.48 / 19.37, 12 4.49 / 2.39, 14 33.28 / 4.82, 15
// 2.72 / 1.86 m (free closer in all four); seed 13 ends at t = 120 s in stage 1 under both
// (its first fracture reaches the container at (2.0, 3.7) m), no sample. Medians over four:
// fixed 31.48, free 4.82 m.
TEST(Ch3, FreeTreatmentBringsTheSecondSequentialFractureCloser) {
  auto distance = [](const std::string& name, long seed) -> double {
    const RunResult r = run_scene(name, seed);
    const auto& fr = r.summary.at("fractures");
    EXPECT_EQ(fr.size(), 2u) << name;
    if (fr.size() != 2) return NAN;
    // A run that ended (time.stop_at_boundary) before its second cluster took fluid has no
    // second fracture to measure: no sample (seed 15 ends so at t = 69 s under both
    // treatments). The same rule as cases/ch3/trends.py.
    const double taken =
        r.summary.at("wellbores")[0].at("clusters")[1].at("volume_taken_m3").get<double>();
    if (!(taken > 0)) {
      std::printf(
          "%s seed %ld: ended at t = %.1f s (%s), before the second cluster took fluid: "
          "no sample\n",
          name.c_str(), seed, r.end_time, r.stop_reason.c_str());
      return NAN;
    }
    const double d =
        std::abs(fr[1].at("tip_m")[0].get<double>() - fr[0].at("source_m")[0].get<double>());
    std::printf("%s seed %ld: second tip %.2f m from the first cluster (lengths %.1f, %.1f m)\n",
                name.c_str(), seed, d, fr[0].at("length_m").get<double>(),
                fr[1].at("length_m").get<double>());
    return d;
  };
  auto median = [&](const std::string& name) {
    return median_over_seeds(name, [&](long seed) { return distance(name, seed); });
  };
  const double fixed = median("two_sequential_30ft_fixed");
  const double free = median("two_sequential_30ft_free");
  EXPECT_LT(free, fixed - 2.0);
}
