// Accuracy vs cost of the zigzag mapping (issue 4, mapper/mapping.hpp): two fractures in a
// 100 m x 100 m x 10 m reservoir, mapped onto n x n grids (default n = 20, 40, 80, 160, 320):
//
//   F1  straight, 60 m at 30 degrees to x through (48.7, 51.3) m (one segment),
//   F2  curved, a 140-degree arc of radius 25 m centred at (50.4, 100.3) m, cut into 48
//       segments (its mid-point (50.4, 75.3) m is the lowest point),
//   F3  nonplanar, DEM-like: ~290 segments of 0.25 m wiggling about a 10-degree axis,
//       tapered aperture with a pinch (nonplanar() below); end-to-end T only,
//
// aperture b = 0.1 mm, conductivity C = b^3 / 12, matrix 1e-15 m^2, porosity 0.1 (F1's
// dimensionless conductivity C / (k_m L / 2) = 2.8: finite, so production depends on it).
//
//   bench_mapping [--sizes 20,40,80,160,320] [--steps 20] [--csv FILE]
//
// Per size: the end-to-end transmissibility error of each fracture mapped alone, measured
// by flow: the built-in model's steady state between two BHP wells of very large index in
// the cells of the fracture's two end points, in a matrix of 1e-22 m^2, T = q mu / dp,
// against the analytic C h / L (L the polyline length), with and without the path-length
// correction (the mapper's own series-resistance estimate, MapResult::
// transmissibility_error, is in the CSV); mapping time (both fractures together); built-in
// flow time (model construction + run); and the production quantity: cumulative production
// of BHP producers at the mid-points of F1 and F2 (10 MPa, from 20 MPa) after 20 one-day
// steps, relative to the finest grid. Production is also given without the path-length
// correction (against the corrected finest grid).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "flow/builtin.hpp"
#include "mapper/fractures.hpp"
#include "mapper/mapping.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string load() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

std::vector<int> parse_list(const std::string& s) {
  std::vector<int> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::atoi(item.c_str()));
  return v;
}

constexpr double kSide = 100, kH = 10, kB = 1e-4;
constexpr double kP0 = 2e7, kBhp = 1e7, kDay = 86400;

mapper::Segment segment(double x0, double y0, double x1, double y1) {
  mapper::Segment s;
  s.x0 = x0;
  s.y0 = y0;
  s.x1 = x1;
  s.y1 = y1;
  s.aperture = kB;
  s.conductivity = mapper::parallel_plate_conductivity(kB);
  return s;
}

const double kF1x = 48.7, kF1y = 51.3, kF2x = 50.4, kF2y = 100.3, kR = 25;

std::vector<mapper::Segment> straight() {
  const double a = M_PI / 6, h = 30;
  return {segment(kF1x - h * std::cos(a), kF1y - h * std::sin(a), kF1x + h * std::cos(a),
                  kF1y + h * std::sin(a))};
}

std::vector<mapper::Segment> curved() {
  std::vector<mapper::Segment> v;
  const int m = 48;
  const double a0 = 200 * M_PI / 180, a1 = 340 * M_PI / 180;
  for (int k = 0; k < m; ++k) {
    const double t0 = a0 + (a1 - a0) * k / m, t1 = a0 + (a1 - a0) * (k + 1) / m;
    v.push_back(segment(kF2x + kR * std::cos(t0), kF2y + kR * std::sin(t0),
                        kF2x + kR * std::cos(t1), kF2y + kR * std::sin(t1)));
  }
  return v;
}

// F3: a DEM-like nonplanar fracture, 0.25 m segments (fracsim's bond scale) wiggling +-35
// degrees about a 10-degree axis from (12, 8) m, 60 m along the axis, aperture tapering
// from kB at the middle to 0.4 kB at the ends with a pinch (0.2 kB, C / 125) over 1 m at a
// third of its length: it exercises the per-cell series combination of many segments.
std::vector<mapper::Segment> nonplanar() {
  std::vector<mapper::Segment> v;
  const double th = 10 * M_PI / 180, dev = 35 * M_PI / 180, l = 0.25;
  const int m = static_cast<int>(60 / (l * std::cos(dev)));
  double x = 12, y = 8;
  for (int k = 0; k < m; ++k) {
    const double a = th + (k % 2 ? -dev : dev);
    mapper::Segment s = segment(x, y, x + l * std::cos(a), y + l * std::sin(a));
    s.aperture = kB * (0.4 + 0.6 * std::sin(M_PI * (k + 0.5) / m));
    if (std::abs(k - m / 3) < 2) s.aperture = 0.2 * kB;
    s.conductivity = mapper::parallel_plate_conductivity(s.aperture);
    v.push_back(s);
    x = s.x1;
    y = s.y1;
  }
  return v;
}

mapper::GridSpec spec(int n) {
  mapper::GridSpec g;
  g.nx = g.ny = n;
  g.nz = 1;
  g.dx = g.dy = kSide / n;
  g.dz = kH;
  return g;
}

mapper::Matrix matrix() {
  mapper::Matrix m;
  m.permeability = 1e-15;
  m.porosity = 0.1;
  return m;
}

struct Production {
  double q1 = 0, q2 = 0;  // cumulative production (m^3) of PROD1, PROD2
  double seconds = 0;
};

Production produce(const flow::Grid& g, int steps) {
  auto well = [&](const char* name, double x, double y) {
    flow::Well w;
    w.name = name;
    w.completions = {{static_cast<int>(x / g.dx), static_cast<int>(y / g.dy), 0, 0.0}};
    w.control = flow::WellControl::kBhp;
    w.target = kBhp;
    w.radius = 0.02;  // below r_eq = 0.198 dx = 0.062 m at n = 320
    return w;
  };
  flow::Fluid f;
  f.viscosity = 1e-3;
  f.total_compressibility = 1e-9;
  f.reference_pressure = kP0;
  const auto t0 = Clock::now();
  flow::BuiltinModel model(g, f, {well("PROD1", kF1x, kF1y), well("PROD2", kF2x, kF2y - kR)});
  const flow::Series s = model.run(std::vector<double>(steps, kDay), false);
  Production p;
  p.seconds = since(t0);
  for (size_t k = 0; k < s.time.size(); ++k) {
    p.q1 -= s.rate[0][k] * kDay;
    p.q2 -= s.rate[1][k] * kDay;
  }
  return p;
}

// End-to-end transmissibility (m^3) of one fracture measured by steady flow, and the
// mapper's own estimate of its relative error.
struct Transmissibility {
  double flow = 0, exact = 0, mapper = 0;
  double balance = 0;  // |q_in + q_out| / q_in at the end (steady state check)
};

Transmissibility end_to_end(const std::vector<mapper::Segment>& f, const mapper::GridSpec& g,
                            const mapper::MapOptions& o) {
  mapper::Matrix tight = matrix();
  tight.permeability = 1e-22;
  const mapper::MapResult m = mapper::map_zigzag(f, g, tight, o);
  Transmissibility t;
  t.mapper = m.transmissibility_error;
  double res = 0;  // series resistance sum(l / C) of the polyline
  for (const auto& s : f) res += s.length() / s.conductivity;
  t.exact = g.dz * g.nz / res;
  flow::Fluid fl;
  fl.viscosity = 1e-3;
  fl.total_compressibility = 1e-12;
  fl.reference_pressure = kP0;
  auto well = [&](const char* name, double x, double y, double p) {
    const int i = std::min(g.nx - 1, static_cast<int>(x / g.dx));
    const int j = std::min(g.ny - 1, static_cast<int>(y / g.dy));
    const int c = m.grid.index(i, j, 0);
    const double k = std::max(m.grid.kx[c], m.grid.ky[c]);
    flow::Well w;
    w.name = name;
    // 1e4 times the cell's face transmissibility: the well holds p in its cell.
    w.completions = {{i, j, 0, 1e4 * k * g.dz / fl.viscosity}};
    w.control = flow::WellControl::kBhp;
    w.target = p;
    return w;
  };
  const double dp = 1e6;
  flow::BuiltinModel model(
      m.grid, fl,
      {well("A", f.front().x0, f.front().y0, kP0 + dp), well("B", f.back().x1, f.back().y1, kP0)});
  const flow::Series s = model.run({1e9, 1e11, 1e13, 1e15}, false);
  const double qa = s.rate[0].back(), qb = s.rate[1].back();
  const double pa = s.bhp[0].back(), pb = s.bhp[1].back();
  t.flow = qa * fl.viscosity / (pa - pb);
  t.balance = std::abs(qa + qb) / std::abs(qa);
  return t;
}

struct Row {
  int n = 0;
  long cells = 0, frac_cells = 0;
  Transmissibility tr[6];  // F1, F2 corrected; F1, F2 uncorrected; F3 corrected, uncorrected
  double pv_err = 0;
  double map_s = 0;
  Production on, off;
};

}  // namespace

int main(int argc, char** argv) {
  std::vector<int> sizes = {20, 40, 80, 160, 320};
  int steps = 20;
  std::string csv = "mapping.csv";
  for (int k = 1; k < argc; ++k) {
    const std::string s = argv[k];
    const bool has = k + 1 < argc;
    if (s == "--sizes" && has) {
      sizes = parse_list(argv[++k]);
    } else if (s == "--steps" && has) {
      steps = std::atoi(argv[++k]);
    } else if (s == "--csv" && has) {
      csv = argv[++k];
    } else {
      std::fprintf(stderr, "usage: bench_mapping [--sizes LIST] [--steps N] [--csv FILE]\n");
      return 2;
    }
  }
  std::printf("load %s\n", load().c_str());
  const auto f1 = straight(), f2 = curved(), f3 = nonplanar();
  std::vector<mapper::Segment> both = f1;
  both.insert(both.end(), f2.begin(), f2.end());
  mapper::MapOptions on, off;
  off.path_correction = false;

  std::vector<Row> rows;
  for (int n : sizes) {
    const mapper::GridSpec g = spec(n);
    Row r;
    r.n = n;
    r.tr[0] = end_to_end(f1, g, on);
    r.tr[1] = end_to_end(f2, g, on);
    r.tr[2] = end_to_end(f1, g, off);
    r.tr[3] = end_to_end(f2, g, off);
    r.tr[4] = end_to_end(f3, g, on);
    r.tr[5] = end_to_end(f3, g, off);
    auto t0 = Clock::now();
    const mapper::MapResult m = mapper::map_zigzag(both, g, matrix(), on);
    r.map_s = since(t0);
    r.cells = m.grid.cells();
    r.frac_cells = m.fracture_cells;
    r.pv_err = m.pore_volume_error;
    r.on = produce(m.grid, steps);
    r.off = produce(mapper::map_zigzag(both, g, matrix(), off).grid, steps);
    rows.push_back(r);
    std::fprintf(stderr, "n=%d done [load %s]\n", n, load().c_str());
  }
  const Row& ref = rows.back();
  std::printf(
      "\n| n | dx (m) | frac cells | T err F1 | T err F2 | T err uncorr. F1 / F2 | "
      "map | flow | cum F1 (m^3) | vs finest | cum F2 (m^3) | vs finest | "
      "uncorr. vs finest F1 / F2 | T err F3 (uncorr.) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::ofstream out(csv);
  out << "n,dx,cells,fracture_cells,terr_f1,terr_f2,terr_f1_raw,terr_f2_raw,"
         "mapper_terr_f1,mapper_terr_f2,mapper_terr_f1_raw,mapper_terr_f2_raw,balance_max,"
         "pv_err,map_s,flow_s,cum_f1,cum_f2,err_f1,err_f2,cum_f1_raw,cum_f2_raw,err_f1_raw,"
         "err_f2_raw,terr_f3,terr_f3_raw,mapper_terr_f3\n";
  for (const Row& r : rows) {
    double te[6], bal = 0;
    for (int k = 0; k < 6; ++k) {
      te[k] = r.tr[k].flow / r.tr[k].exact - 1;
      bal = std::max(bal, r.tr[k].balance);
    }
    const double e1 = r.on.q1 / ref.on.q1 - 1, e2 = r.on.q2 / ref.on.q2 - 1;
    const double e1r = r.off.q1 / ref.on.q1 - 1, e2r = r.off.q2 / ref.on.q2 - 1;
    std::printf(
        "| %d | %.4g | %ld | %+.4f | %+.4f | %+.3f / %+.3f | %.4f s | %.3f s | %.4g | "
        "%+.4f | %.4g | %+.4f | %+.4f / %+.4f | %+.4f (%+.3f) |\n",
        r.n, kSide / r.n, r.frac_cells, te[0], te[1], te[2], te[3], r.map_s, r.on.seconds, r.on.q1,
        e1, r.on.q2, e2, e1r, e2r, te[4], te[5]);
    out << r.n << ',' << kSide / r.n << ',' << r.cells << ',' << r.frac_cells;
    for (int k = 0; k < 4; ++k) out << ',' << te[k];
    for (int k = 0; k < 4; ++k) out << ',' << r.tr[k].mapper;
    out << ',' << bal << ',' << r.pv_err << ',' << r.map_s << ',' << r.on.seconds << ',' << r.on.q1
        << ',' << r.on.q2 << ',' << e1 << ',' << e2 << ',' << r.off.q1 << ',' << r.off.q2 << ','
        << e1r << ',' << e2r << ',' << te[4] << ',' << te[5] << ',' << r.tr[4].mapper << '\n';
  }
  std::printf("\nload %s; CSV %s\n", load().c_str(), csv.c_str());
}
