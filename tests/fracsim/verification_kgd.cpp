// Fracture toughness of the lattice by its own test (issue 3, for the KGD verification in
// verification_kgd_slow.cpp): a dry straight crack of half-length a, pressure ramped in
// small load steps, the pressure at the first broken bond gives K_Ic = p_c sqrt(pi a).
// The scene is cases/verification/kic.yaml with the crack and the domain (6 a square,
// exact far field) scaled to each a.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "common/fs.hpp"
#include "fracsim/run.hpp"

using namespace fracsim;

namespace {

// Replaces the line that starts with `key` (after indentation) by `line`.
std::string replace_line(std::string text, const std::string& key, const std::string& line) {
  std::size_t at = text.find("\n" + key);
  if (at == std::string::npos) at = text.find("\n  " + key);
  if (at == std::string::npos) throw std::runtime_error("no line " + key);
  const std::size_t end = text.find('\n', at + 1);
  return text.substr(0, at + 1) + line + text.substr(end);
}

struct KicRun {
  double a = 0, p_c = 0, resolution = 0, k_ic = 0;
  std::size_t particles = 0;
  int seed = 0;
};

// p_c: load fraction of the first event times the full pressure; the ramp goes to twice the
// expected p_c (k_guess / sqrt(pi a)) in `steps` steps, so it resolves p_c to 2 / steps.
KicRun measure_kic(double a, int seed, double k_guess = 10e6, int steps = 400) {
  std::string text = common::read_file(FRACPIPE_SOURCE_DIR "/cases/verification/kic.yaml");
  const double w = 6 * a, pmax = 2 * k_guess / std::sqrt(M_PI * a);
  text = replace_line(text, "seed:", fmt::format("seed: {}", seed));
  text = replace_line(
      text, "domain:",
      fmt::format("domain: {{width: {0} m, height: {0} m, boundary: sneddon_far_field}}", w));
  text = replace_line(text, "- {center:",
                      fmt::format("  - {{center: [{0} m, {0} m], length: {1} m, angle: 0 deg, "
                                  "pressure: {2} Pa}}",
                                  w / 2, 2 * a, pmax));
  text = replace_line(text, "load:", fmt::format("load: {{steps: {}}}", steps));
  Scene s = parse_scene(text, "kic.yaml");
  RunOptions o;
  o.cache_dir = "-";
  o.quiet = true;
  const RunResult r = simulate(s, o);
  KicRun k;
  k.a = a;
  k.seed = seed;
  k.particles = r.packing.size();
  k.resolution = pmax / steps;
  if (r.events.empty()) return k;
  double t0 = 1e300;
  for (const Event& e : r.events) t0 = std::min(t0, e.time);
  k.p_c = t0 * pmax;
  k.k_ic = k.p_c * std::sqrt(M_PI * a);
  return k;
}

}  // namespace

// K_Ic by the pressurised-crack test for a = 5, 10, 15 mean diameters (d = 0.2 m) and two
// packings. Measured (this machine, sd 0 strengths, 400-step ramps, 0.5% resolution):
// a/d = 5, 10, 15, 20, 30 give 10.9/10.7, 9.9/12.9, 9.8/10.8, 9.0/8.1, 9.8/- MPa m^0.5
// (seeds 3/4): no trend with a beyond a/d = 5, a scatter of about +-20% from the tip's
// bond geometry. At a/d = 3 the test gives 10.3 and 17.3: LEFM no longer holds there.
// Band asserted: every run within 30% of the mean of the six (the scatter measured, with
// margin), and p_c resolved to better than 1%.
TEST(KGD, LatticeToughnessByPressurisedCrack) {
  std::vector<KicRun> runs;
  for (double a : {1.0, 2.0, 3.0})
    for (int seed : {3, 4}) runs.push_back(measure_kic(a, seed));
  double mean = 0;
  for (const KicRun& k : runs) {
    ASSERT_GT(k.p_c, 0) << "no bond broke up to twice the expected p_c at a = " << k.a;
    mean += k.k_ic / runs.size();
  }
  double worst = 0;
  for (const KicRun& k : runs) {
    const double dev = k.k_ic / mean - 1;
    worst = std::max(worst, std::abs(dev));
    std::printf(
        "K_Ic: a = %.2f m (a/d = %.0f), seed %d, %zu particles: p_c = %.4g MPa (ramp step "
        "%.3g MPa), K_Ic = %.4g MPa m^0.5 (%+.1f%% from the mean)\n",
        k.a, k.a / 0.2, k.seed, k.particles, k.p_c / 1e6, k.resolution / 1e6, k.k_ic / 1e6,
        100 * dev);
    EXPECT_LT(k.resolution / k.p_c, 0.01);
    EXPECT_LT(std::abs(dev), 0.30) << "K_Ic depends on a or the packing beyond the band";
  }
  std::printf("K_Ic mean %.4g MPa m^0.5 over %zu runs, largest deviation %.1f%%\n", mean / 1e6,
              runs.size(), 100 * worst);
  RecordProperty("k_ic_mean_Pa_sqrt_m", std::to_string(mean));
}
