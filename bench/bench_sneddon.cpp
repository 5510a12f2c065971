// Accuracy vs cost on Sneddon's pressurised crack (cases/verification/sneddon.yaml with the
// particle size varied): half-length a = 20 m, 160 m (8 a) square domain whose edge particles
// are held at the exact infinite-medium Sneddon displacement (domain.boundary:
// sneddon_far_field), p = 1 MPa, E = 40 GPa, nu = 0.2, unbreakable bonds, calibrate_poisson
// off, direct solver, no packing cache. Maximum opening = amplitude w0 of the least-squares
// fit w0 sqrt(1 - s^2/a^2) over all cut bonds.
//
//   bench_sneddon [--ratios 5,10,15,20,25] [--seeds 3,4] [--csv FILE] [--quick]
//
// ratio = a / d with d = r_min + r_max the mean particle diameter (r in [0.4 d, 0.6 d]).
// Writes one CSV row per (ratio, seed): particles, errors, wall times of genesis,
// calibration, mechanics (solve) and the whole simulate() call.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "fracsim/run.hpp"
#include "fracsim/scene.hpp"

using namespace fracsim;

namespace {

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::atof(item.c_str()));
  return v;
}

long vm_hwm_kib() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::atol(line.c_str() + 6);
  return -1;
}

std::string scene_text(double a, double ratio, long seed) {
  const double d = a / ratio, side = 8 * a;
  return fmt::format(
      "seed: {}\n"
      "domain: {{width: {} m, height: {} m, boundary: sneddon_far_field}}\n"
      "particles: {{r_min: {} m, r_max: {} m}}\n"
      "rock:\n"
      "  youngs_modulus: 40 GPa\n"
      "  poisson_ratio: 0.2\n"
      "  critical_strain: {{mean: 1.0, sd: 0}}\n"
      "  critical_rotation: {{mean: 10 rad, sd: 0 rad}}\n"
      "mechanics: {{calibrate_poisson: false}}\n"
      "cracks:\n"
      "  - {{center: [{} m, {} m], length: {} m, angle: 0 deg, pressure: 1 MPa}}\n",
      seed, side, side, 0.4 * d, 0.6 * d, side / 2, side / 2, 2 * a);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> ratios = {5, 10, 15, 20, 25};
  std::vector<double> seeds = {3, 4};
  std::string csv = "sneddon.csv";
  double a = 20;
  for (int k = 1; k < argc; ++k) {
    const std::string s = argv[k];
    const bool has = k + 1 < argc;
    if (s == "--ratios" && has) {
      ratios = parse_list(argv[++k]);
    } else if (s == "--seeds" && has) {
      seeds = parse_list(argv[++k]);
    } else if (s == "--csv" && has) {
      csv = argv[++k];
    } else if (s == "--quick") {
      ratios = {3, 5};
      seeds = {3};
    } else {
      std::fprintf(stderr,
                   "usage: bench_sneddon [--ratios 5,10,15,20,25] [--seeds 3,4] [--csv FILE] "
                   "[--quick]\n");
      return 2;
    }
  }
  spdlog::set_level(spdlog::level::err);
  std::ofstream f(csv);
  f << "a_over_d,seed,d_m,particles,bonds,cut_bonds,E_prime_Pa,max_opening_ratio,"
       "max_opening_error,profile_l2,genesis_s,calibration_s,solve_s,total_s,wall_s,"
       "final_residual,vmhwm_MiB\n";
  std::printf("%6s %5s %9s %6s %10s %10s %9s %9s %9s %9s\n", "a/d", "seed", "particles", "cuts",
              "|wmax-1|", "L2", "genesis", "calib", "solve", "total");
  for (double ratio : ratios)
    for (double sd : seeds) {
      const long seed = static_cast<long>(sd);
      const Scene scene =
          parse_scene(scene_text(a, ratio, seed), fmt::format("sneddon_a_over_d_{}", ratio));
      RunOptions opt;
      opt.quiet = true;
      opt.cache_dir = "-";
      const auto t0 = std::chrono::steady_clock::now();
      const RunResult r = simulate(scene, opt);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const CrackResult& cr = r.cracks.at(0);
      const double Ep = r.calibration.measured.plane_strain_modulus;
      const double p = cr.crack.pressure, ah = cr.crack.half_length;
      // Maximum opening = amplitude of the least-squares fit w0 sqrt(1 - s^2/a^2) over all
      // cuts (as in tests/fracsim/verification_sneddon.cpp; a single cut scatters 10-15%).
      double num = 0, den = 0, fw = 0, ff = 0;
      for (std::size_t k = 0; k < cr.cuts.size(); ++k) {
        const double s = cr.cuts[k].s;
        const double shape = std::sqrt(std::max(0.0, 1 - s * s / (ah * ah)));
        const double exact = 4 * p * ah / Ep * shape;
        num += (cr.opening[k] - exact) * (cr.opening[k] - exact);
        den += exact * exact;
        fw += shape * cr.opening[k];
        ff += shape * shape;
      }
      const double ratio_max = (fw / ff) / (4 * p * ah / Ep), l2 = std::sqrt(num / den);
      const auto& t = r.summary["timing_s"];
      auto tget = [&](const char* k) { return t.contains(k) ? t[k].get<double>() : 0.0; };
      std::printf("%6.1f %5ld %9zu %6zu %10.4f %10.4f %9.2f %9.2f %9.2f %9.2f\n", ratio, seed,
                  r.packing.size(), cr.cuts.size(), std::abs(ratio_max - 1), l2, tget("genesis"),
                  tget("calibration"), tget("mechanics"), tget("total"));
      std::fflush(stdout);
      f << fmt::format(
          "{},{},{},{},{},{},{:.6g},{:.6f},{:.6f},{:.6f},{:.4f},{:.4f},{:.4f},{:.4f},"
          "{:.4f},{:.3g},{:.1f}\n",
          ratio, seed, a / ratio, r.packing.size(), r.packing.bonds.size(), cr.cuts.size(), Ep,
          ratio_max, std::abs(ratio_max - 1), l2, tget("genesis"), tget("calibration"),
          tget("mechanics"), tget("total"), wall, r.final_residual, vm_hwm_kib() / 1024.0);
      f.flush();
    }
  std::printf("wrote %s\n", csv.c_str());
  return 0;
}
