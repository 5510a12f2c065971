// KGD, toughness dominated, quasi-static volume-controlled form (issue 3, DESIGN 7):
// low-viscosity fluid injected slowly into a short notch (cases/verification/kgd.yaml);
// half-length (extent of the broken bonds) and net pressure against the injected volume V
// per unit thickness, compared with a(V) = (E' V^2 / (4 pi G_c))^(1/3) and
// p(V) = (2 E' G_c^2 / (pi V))^(1/3), G_c = K_Ic^2 / E', K_Ic measured first by the
// lattice's own pressurised-crack test (as verification_kgd.cpp). Slow: the coupled run
// takes 4-15 minutes on the shared 2-core machine (241 s and 857 s measured, 14 837 particles).
//
// MEASURED: THIS ASSERTION FAILS (seed 3; left as is, not loosened). 2026-12-18, seventh
// session (closing flow solve, best-iterate ending, 758f073): 41 breaks in 123 steps, 89
// compared, worst half-length 25.4%, worst pressure 60.4%, 48 s. Over five packings
// (cases/verification/kgd_seeds.py) the mean curve is 14% short and 25% high: the growing
// crack's resistance is above the notch's K_Ic (docs/verification.md). 2026-12-14, with the
// apertures normal to the local crack: a 1-25% short (mean -12.6%), p -17% to +61% (mean
// +19.6%), 332 s. Before that change, with K_Ic = 10.82
// MPa m^0.5 from the notch test, over the 66 steps with 2 a0 <= a <= W/8 the half-length
// is 2-29% short (mean -14%) and the pressure 4-83% high (mean +33%). Why: the lattice
// crack grows stick-slip. It arrests for long stretches (e.g. 283-418 s at a = 1.92-1.97 m,
// the tip kinked 0.8 m off the notch line) while the pressure climbs to an effective
// p sqrt(pi a) of up to 16.5 MPa m^0.5, then jumps; right after a jump it is close
// (433 s: a -3.4%, p +13%). The fluid-loaded crack itself is elastic as Sneddon says: the
// printed V_Sneddon = 2 pi p a^2 / E' stays within a few % of the injected volume. So the
// growth resistance of the propagating lattice crack is higher, and more variable, than
// the initiation toughness of a straight cut notch that K_Ic measures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "common/fs.hpp"
#include "fracsim/run.hpp"

using namespace fracsim;

namespace {

std::string replace_line(std::string text, const std::string& key, const std::string& line) {
  std::size_t at = text.find("\n" + key);
  if (at == std::string::npos) at = text.find("\n  " + key);
  if (at == std::string::npos) throw std::runtime_error("no line " + key);
  const std::size_t end = text.find('\n', at + 1);
  return text.substr(0, at + 1) + line + text.substr(end);
}

// K_Ic = p_c sqrt(pi a) from cases/verification/kic.yaml scaled to half-length a (domain
// 6 a, exact far field), ramp to twice the expected p_c in 400 steps (0.5% resolution).
double measure_kic(double a, int seed) {
  std::string text = common::read_file(FRACPIPE_SOURCE_DIR "/cases/verification/kic.yaml");
  const double w = 6 * a, pmax = 2 * 10e6 / std::sqrt(M_PI * a);
  text = replace_line(text, "seed:", fmt::format("seed: {}", seed));
  text = replace_line(
      text, "domain:",
      fmt::format("domain: {{width: {0} m, height: {0} m, boundary: sneddon_far_field}}", w));
  text = replace_line(text, "- {center:",
                      fmt::format("  - {{center: [{0} m, {0} m], length: {1} m, angle: 0 deg, "
                                  "pressure: {2} Pa}}",
                                  w / 2, 2 * a, pmax));
  Scene s = parse_scene(text, "kic.yaml");
  RunOptions o;
  o.cache_dir = "-";
  o.quiet = true;
  const RunResult r = simulate(s, o);
  double t0 = 1e300;
  for (const Event& e : r.events) t0 = std::min(t0, e.time);
  return r.events.empty() ? 0.0 : t0 * pmax * std::sqrt(M_PI * a);
}

}  // namespace

TEST(KGD, ToughnessDominatedVolumeControlled) {
  // K_Ic: mean of a = 1, 2, 3 m (5-15 diameters), seeds 3 and 4.
  double kic = 0;
  for (double a : {1.0, 2.0, 3.0})
    for (int seed : {3, 4}) kic += measure_kic(a, seed) / 6;
  ASSERT_GT(kic, 0);
  const Scene s = load_scene(FRACPIPE_SOURCE_DIR "/cases/verification/kgd.yaml");
  RunOptions o;
  o.cache_dir = "-";
  o.quiet = true;
  const RunResult r = simulate(s, o);
  ASSERT_EQ(r.wellbores.size(), 1u);
  EXPECT_LE(r.max_mass_balance_error, 1e-8);
  const double Ep = r.calibration.measured.plane_strain_modulus, Gc = kic * kic / Ep;
  const double Q0 = s.injections[0].rate / s.thickness, mu = s.viscosity;
  const double Kp = 4 * std::sqrt(2 / M_PI) * kic;
  const double Km = Kp * std::pow(Ep * Ep * Ep * 12 * mu * Q0, -0.25);
  const double a0 = s.cracks[0].half_length, xc = s.cracks[0].cx, W = s.packing.box.width;
  std::printf(
      "KGD: %zu particles, K_Ic %.4g MPa m^0.5, E' %.4g GPa, K_m = %.3g, %zu breaks, %ld "
      "steps\n",
      r.packing.size(), kic / 1e6, Ep / 1e9, Km, r.events.size(), r.flow_steps);
  EXPECT_GT(Km, 4.0);  // toughness dominated (Detournay 2004: K_m > ~4)
  // Compared where the crack is much longer than the notch (a >= 2 a0) and shorter than an
  // eighth of the block (the walls are then >= 4 a away; the Sneddon study measured 6-10%
  // too small openings at 4 a, see docs/verification.md).
  const auto& w = r.wellbores[0];
  int compared = 0;
  double worst_a = 0, worst_p = 0;
  std::size_t seen = 0;
  for (std::size_t k = 0; k < w.time.size(); ++k) {
    const double V = Q0 * w.time[k];
    double lo = xc - a0, hi = xc + a0;
    for (const Event& e : r.events)
      if (e.time <= w.time[k] * (1 + 1e-12)) lo = std::min(lo, e.x), hi = std::max(hi, e.x);
    const double a = 0.5 * (hi - lo);
    const double a_th = std::cbrt(Ep * V * V / (4 * M_PI * Gc));
    const double p_th = std::cbrt(2 * Ep * Gc * Gc / (M_PI * V));
    const bool in = a >= 2 * a0 && a <= W / 8;
    std::size_t upto = 0;
    for (const Event& e : r.events) upto += e.time <= w.time[k] * (1 + 1e-12);
    const bool broke = upto > seen;
    seen = upto;
    std::printf("%s K_eff = p sqrt(pi a) %.3g MPa m^0.5, V_Sneddon / V %.3f\n",
                broke ? "break step" : "arrested  ", w.pressure[k] * std::sqrt(M_PI * a) / 1e6,
                2 * M_PI * w.pressure[k] * a * a / Ep / V);
    std::printf(
        "t %7.1f s V %.3e m^2: a %.3f m (exact %.3f, %+5.1f%%), p %.3f MPa (exact %.3f, "
        "%+5.1f%%)%s\n",
        w.time[k], V, a, a_th, 100 * (a / a_th - 1), w.pressure[k] / 1e6, p_th / 1e6,
        100 * (w.pressure[k] / p_th - 1), in ? " *" : "");
    if (!in) continue;
    ++compared;
    worst_a = std::max(worst_a, std::abs(a / a_th - 1));
    worst_p = std::max(worst_p, std::abs(w.pressure[k] / p_th - 1));
  }
  std::printf("KGD: %d steps compared, largest error: half-length %.1f%%, pressure %.1f%%\n",
              compared, 100 * worst_a, 100 * worst_p);
  ASSERT_GE(compared, 5);
  EXPECT_LT(worst_a, 0.15);
  EXPECT_LT(worst_p, 0.15);
}
