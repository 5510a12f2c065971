// Accuracy vs cost of the coupling knobs on the KGD toughness-dominated scene
// (cases/verification/kgd_small.yaml: 12 m square, notch a0 = 0.4 m, 0.1 cP at 1e-5 m^3/s):
// mechanics.bonds_per_solve and batch_separation, flow.coupling.max_iterations / tolerance,
// time.max_step.
// Error of half-length and pressure against the quasi-static KGD formulas (DESIGN 7) over
// 2 a0 <= a <= W/8 with the given K_Ic, and against a reference run (tight coupling, 1 s
// steps) interpolated in time; wall time of simulate().
//
//   bench_kgd [--kic 10.82e6] [--seed 3] [--csv FILE] [--layout hexagonal]
//
// K_Ic default: the mean measured by tests/fracsim/verification_kgd.cpp. --layout hexagonal
// runs the same scene on the regular lattice (particles.layout, equal discs of radius 0.1 m;
// pass that lattice's K_Ic, --kic 9.667e6): there the error against the formulas is the
// coupling's and the discretisation's, without the random packing's tip-to-tip scatter.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/fs.hpp"
#include "fracsim/run.hpp"
#include "fracsim/scene.hpp"

using namespace fracsim;

namespace {

struct Series {
  std::vector<double> t, a, p;
  double wall = 0, Ep = 0;
  long steps = 0, breaks = 0;
};

Series run(const std::string& text, long seed) {
  Scene s = parse_scene(text, "kgd_small.yaml");
  s.seed = seed;
  s.packing.seed = static_cast<std::uint64_t>(seed);
  RunOptions o;
  o.cache_dir = "-";
  o.quiet = true;
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult r = simulate(s, o);
  Series out;
  out.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.Ep = r.calibration.measured.plane_strain_modulus;
  out.steps = r.flow_steps;
  out.breaks = static_cast<long>(r.events.size());
  const double a0 = s.cracks[0].half_length, xc = s.cracks[0].cx;
  const auto& w = r.wellbores.at(0);
  for (std::size_t k = 0; k < w.time.size(); ++k) {
    double lo = xc - a0, hi = xc + a0;
    for (const Event& e : r.events)
      if (e.time <= w.time[k] * (1 + 1e-12)) lo = std::min(lo, e.x), hi = std::max(hi, e.x);
    out.t.push_back(w.time[k]);
    out.a.push_back(0.5 * (hi - lo));
    out.p.push_back(w.pressure[k]);
  }
  return out;
}

double interp(const std::vector<double>& x, const std::vector<double>& y, double v) {
  if (v <= x.front()) return y.front();
  if (v >= x.back()) return y.back();
  const std::size_t k = std::upper_bound(x.begin(), x.end(), v) - x.begin();
  const double f = (v - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + f * (y[k] - y[k - 1]);
}

// Replaces the line that starts with `key` (after indentation) by `line`.
std::string replace_line(std::string text, const std::string& key, const std::string& line) {
  std::size_t at = text.find("\n" + key);
  if (at == std::string::npos) at = text.find("\n  " + key);
  if (at == std::string::npos) throw std::runtime_error("no line " + key);
  const std::size_t end = text.find('\n', at + 1);
  return text.substr(0, at + 1) + line + text.substr(end);
}

}  // namespace

int main(int argc, char** argv) {
  double kic = 10.82e6;
  long seed = 3;
  std::string csv = "bench_kgd.csv", layout = "random";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    if (k == "--kic")
      kic = std::atof(argv[i + 1]);
    else if (k == "--seed")
      seed = std::atol(argv[i + 1]);
    else if (k == "--csv")
      csv = argv[i + 1];
    else if (k == "--layout")
      layout = argv[i + 1];
  }
  if (layout != "random" && layout != "hexagonal") {
    std::fprintf(stderr, "bench_kgd: --layout %s: expected random or hexagonal\n", layout.c_str());
    return 2;
  }
  spdlog::set_level(spdlog::level::warn);
  std::string base = common::read_file(FRACPIPE_SOURCE_DIR "/cases/verification/kgd_small.yaml");
  if (layout == "hexagonal")
    base = replace_line(base,
                        "particles:", "particles: {r_min: 0.1 m, r_max: 0.1 m, layout: hexagonal}");
  const std::string mech = "mechanics: {calibrate_poisson: false";
  const std::string flow = "flow: {residual_aperture: 10 um";
  const std::string tm = "time: {end: 200 s, step: 1 s, max_step: ";
  struct Variant {
    std::string name, knob, mech, flow, max_step;  // max_step: and the rest of time:
  };
  const std::vector<Variant> variants = {
      {"ref", "coupling tol 1e-6, 100 it, max_step 1 s", "",
       ", coupling: {tolerance: 1.0e-6, max_iterations: 100}", "1 s"},
      {"base", "defaults (iqn-ils, fixed stress, tol 1e-4, 30 it), max_step 5 s, bonds_per_solve 1",
       "", "", "5 s"},
      {"bps4", "bonds_per_solve 4 (separated by 4 bond lengths, the default)",
       ", bonds_per_solve: 4", "", "5 s"},
      {"bps16", "bonds_per_solve 16", ", bonds_per_solve: 16", "", "5 s"},
      {"bps16sep0", "bonds_per_solve 16, batch_separation 0 (the 16 worst, wherever)",
       ", bonds_per_solve: 16, batch_separation: 0", "", "5 s"},
      {"it5", "coupling max_iterations 5", "", ", coupling: {max_iterations: 5}", "5 s"},
      {"tol1e2", "coupling tolerance 1e-2", "", ", coupling: {tolerance: 1.0e-2}", "5 s"},
      {"aitken", "coupling acceleration aitken (iqn-ils is the default)", "",
       ", coupling: {acceleration: aitken}", "5 s"},
      {"exact", "flow stale_factor 0 (every change into the factor; 0.1 is the default)", "",
       ", stale_factor: 0", "5 s"},
      {"stale03", "flow stale_factor 0.3", "", ", stale_factor: 0.3", "5 s"},
      {"voids1", "flow voids_stay_open true (voids opened in a step stay open; false default)", "",
       ", voids_stay_open: true", "5 s"},
      {"relax1", "coupling relaxation 1 (the quasi-Newton's first step unrelaxed; 0.5 default)", "",
       ", coupling: {relaxation: 1.0}", "5 s"},
      {"nofs", "coupling fixed_stress false (the plain flow answer; true default)", "",
       ", coupling: {fixed_stress: false}", "5 s"},
      {"restart",
       "coupling restart_stagnant true (stagnant quasi-Newton steps restart; false default)", "",
       ", coupling: {restart_stagnant: true}", "5 s"},
      {"grow3", "time.growth 3 (the step after a step without breaks; 1.5 default)", "", "",
       "5 s, growth: 3"},
      {"dt20", "max_step 20 s", "", "", "20 s"}};
  std::ofstream out(csv);
  out << "run,knob,steps,breaks,wall_s,mean_abs_a_err,mean_abs_p_err,max_abs_a_err,"
         "max_abs_p_err,a_vs_ref,p_vs_ref\n";
  Series ref;
  const double a0 = 0.4, W = 12.0;
  for (const Variant& v : variants) {
    std::string text = replace_line(base, "mechanics:", mech + v.mech + "}");
    text = replace_line(text, "flow:", flow + v.flow + "}");
    text = replace_line(text, "time:", tm + v.max_step + "}");
    Series s;
    try {
      s = run(text, seed);
    } catch (const std::exception& e) {
      std::printf("%s: failed: %s\n", v.name.c_str(), e.what());
      out << v.name << ",\"" << v.knob << "\",failed,,,,,,,,\n";
      continue;
    }
    if (v.name == "ref") ref = s;
    const double Gc = kic * kic / s.Ep;
    double sa = 0, sp = 0, ma = 0, mp = 0, ra = 0, rp = 0;
    int n = 0, nr = 0;
    for (std::size_t k = 0; k < s.t.size(); ++k) {
      const double V = 1e-5 * s.t[k];
      const double at = std::cbrt(s.Ep * V * V / (4 * M_PI * Gc));
      const double pt = std::cbrt(2 * s.Ep * Gc * Gc / (M_PI * V));
      if (s.a[k] >= 2 * a0 && s.a[k] <= W / 8) {
        ++n;
        sa += std::abs(s.a[k] / at - 1);
        sp += std::abs(s.p[k] / pt - 1);
        ma = std::max(ma, std::abs(s.a[k] / at - 1));
        mp = std::max(mp, std::abs(s.p[k] / pt - 1));
      }
      if (!ref.t.empty() && s.t[k] >= 40) {
        ++nr;
        ra += std::abs(s.a[k] / interp(ref.t, ref.a, s.t[k]) - 1);
        rp += std::abs(s.p[k] / interp(ref.t, ref.p, s.t[k]) - 1);
      }
    }
    n = std::max(n, 1);
    nr = std::max(nr, 1);
    const std::string row =
        fmt::format("{},\"{}\",{},{},{:.2f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f},{:.4f}", v.name,
                    v.knob, s.steps, s.breaks, s.wall, sa / n, sp / n, ma, mp, ra / nr, rp / nr);
    out << row << "\n";
    std::printf("%s\n", row.c_str());
    std::fflush(stdout);
  }
  std::printf("wrote %s\n", csv.c_str());
  return 0;
}
