// Zigzag mapping (DESIGN 4, 7; issue 4): an aligned fracture keeps its conductivity
// exactly; inclined ones keep the end-to-end transmissibility; pore volume is conserved.
//
// Reference: the analytic C h / L of a single fracture in an impermeable matrix (k = 0),
// with fixed pressures in its two end cells. The numerical transmissibility is the flux
// of a steady two-point-flux solve (flow::face_transmissibility, the forward models' own
// harmonic transmissibilities) over the staircase cells, divided by the pressure drop. L
// is the distance between the end cells' centres along the fracture (their projection on
// it): that is where the fixed pressures act. The residual error is the sub-cell offset
// of the end-cell centres from the line, ~ (cell / L); 150 cells keep it near 1%.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>

#include <gtest/gtest.h>
#include <Eigen/Sparse>

#include "flow/builtin.hpp"
#include "mapper/mapping.hpp"
#include "support/tolerances.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
// Issue 4: inclined fractures within 5% of the reference.
constexpr double kInclined = 0.05;

mapper::GridSpec spec(int n) {
  mapper::GridSpec g;
  g.nx = g.ny = n;
  g.dx = g.dy = 1.0;
  g.dz = 2.0;
  return g;
}

// Steady flow over the fracture cells with p = 1 in cell a and p = 0 in cell b; returns
// the flux out of a (m^3 per Pa s, mu = 1).
double end_to_end(const flow::Grid& g, int a, int b) {
  std::map<int, int> id;
  for (int c = 0; c < g.cells(); ++c)
    if (g.fracture[c]) id.emplace(c, static_cast<int>(id.size()));
  const int n = static_cast<int>(id.size());
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  auto fixed = [&](int c) { return c == a || c == b; };
  for (const auto& [c, r] : id) {
    if (fixed(c)) {
      t.emplace_back(r, r, 1.0);
      rhs[r] = c == a ? 1.0 : 0.0;
      continue;
    }
    const int i = c % g.nx, j = c / g.nx;
    const int nb[4][3] = {{i - 1, j, 0}, {i + 1, j, 0}, {i, j - 1, 1}, {i, j + 1, 1}};
    for (const auto& q : nb) {
      if (q[0] < 0 || q[1] < 0 || q[0] >= g.nx || q[1] >= g.ny) continue;
      const int d = g.index(q[0], q[1], 0);
      if (!g.fracture[d]) continue;
      const int lo = std::min(c, d);
      const double T = flow::face_transmissibility(g, lo, q[2]);
      t.emplace_back(r, r, T);
      t.emplace_back(r, id.at(d), -T);
    }
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(A);
  EXPECT_EQ(lu.info(), Eigen::Success);
  const Eigen::VectorXd p = lu.solve(rhs);
  double q = 0;
  const int i = a % g.nx, j = a / g.nx;
  const int nb[4][3] = {{i - 1, j, 0}, {i + 1, j, 0}, {i, j - 1, 1}, {i, j + 1, 1}};
  for (const auto& e : nb) {
    if (e[0] < 0 || e[1] < 0 || e[0] >= g.nx || e[1] >= g.ny) continue;
    const int d = g.index(e[0], e[1], 0);
    if (!g.fracture[d]) continue;
    q += flow::face_transmissibility(g, std::min(a, d), e[2]) * (1.0 - p[id.at(d)]);
  }
  return q;
}

struct Measured {
  double error = 0;  // relative, against C h / L
  double error_uncorrected = 0;
};

Measured inclined(double deg) {
  const auto g = spec(200);
  mapper::Matrix m;
  m.permeability = 0;  // impermeable: only the staircase carries flow
  m.porosity = 0.1;
  mapper::Segment s;
  const double th = deg * kPi / 180, L = 150;
  s.x0 = 20.5;
  s.y0 = 20.5;
  s.x1 = s.x0 + L * std::cos(th);
  s.y1 = s.y0 + L * std::sin(th);
  s.aperture = 1e-3;
  s.conductivity = mapper::parallel_plate_conductivity(s.aperture);
  Measured out;
  for (bool corr : {true, false}) {
    mapper::MapOptions o;
    o.path_correction = corr;
    const auto r = mapper::map_zigzag({s}, g, m, o);
    const int a = r.grid.index(static_cast<int>(s.x0), static_cast<int>(s.y0), 0);
    const int b = r.grid.index(static_cast<int>(s.x1), static_cast<int>(s.y1), 0);
    const auto ca = r.grid.center(a), cb = r.grid.center(b);
    const double lref = (cb[0] - ca[0]) * std::cos(th) + (cb[1] - ca[1]) * std::sin(th);
    const double ref = s.conductivity * g.dz / lref;
    const double e = end_to_end(r.grid, a, b) / ref - 1;
    (corr ? out.error : out.error_uncorrected) = e;
  }
  std::printf("theta = %4.1f deg: transmissibility error %+.4f (without path correction %+.4f)\n",
              deg, out.error, out.error_uncorrected);
  return out;
}

TEST(Zigzag, AlignedFractureKeepsConductivityExactly) {
  const auto g = spec(120);
  mapper::Matrix m;
  m.permeability = 0;
  mapper::Segment s{10.5, 50.5, 100.5, 50.5, 2e-3, 0, 0};
  s.conductivity = mapper::parallel_plate_conductivity(s.aperture);
  const auto r = mapper::map_zigzag({s}, g, m, {});
  EXPECT_EQ(r.fracture_cells, 91);
  for (int i = 10; i <= 100; ++i) {
    const int c = r.grid.index(i, 50, 0);
    ASSERT_EQ(r.grid.fracture[c], 1);
    // k_cell w_cell = k_f b_f (seed eq. 6.1), w_cell = dy.
    EXPECT_NEAR(r.grid.kx[c] * g.dy / s.conductivity, 1.0, fracpipe::tol::kRoundOff);
  }
  const double T = end_to_end(r.grid, r.grid.index(10, 50, 0), r.grid.index(100, 50, 0));
  EXPECT_NEAR(T / (s.conductivity * g.dz / 90.0), 1.0, fracpipe::tol::kRoundOff);
  EXPECT_LT(r.transmissibility_error, fracpipe::tol::kRoundOff);
}

// mapping.max_permeability: the fracture cells' kx, ky, kz are cut to the cap, the matrix
// is not, and the count and the largest permeability before the cap are reported.
TEST(Zigzag, PermeabilityCapCutsOnlyFractureCells) {
  const auto g = spec(120);
  mapper::Matrix m;
  m.permeability = 1e-19;
  mapper::Segment s{10.5, 50.5, 100.5, 50.5, 2e-3, 0, 0};
  s.conductivity = mapper::parallel_plate_conductivity(s.aperture);
  const auto free = mapper::map_zigzag({s}, g, m, {});
  mapper::MapOptions o;
  o.max_permeability = 1e-10;  // ~1e5 mD, below the cells' b^3 / (12 dy) = 6.7e-10 m^2
  const auto capped = mapper::map_zigzag({s}, g, m, o);
  EXPECT_EQ(free.capped_cells, 0);
  EXPECT_EQ(capped.capped_cells, 91);
  EXPECT_NEAR(capped.max_fracture_permeability, free.max_fracture_permeability,
              1e-12 * free.max_fracture_permeability);
  EXPECT_GT(free.max_fracture_permeability, 1e-10);
  for (long c = 0; c < free.grid.cells(); ++c) {
    if (free.grid.fracture[c]) {
      EXPECT_DOUBLE_EQ(capped.grid.kx[c], std::min(free.grid.kx[c], 1e-10));
      EXPECT_DOUBLE_EQ(capped.grid.ky[c], std::min(free.grid.ky[c], 1e-10));
      EXPECT_DOUBLE_EQ(capped.grid.kz[c], std::min(free.grid.kz[c], 1e-10));
    } else {
      EXPECT_EQ(capped.grid.kx[c], free.grid.kx[c]);
    }
    EXPECT_EQ(capped.grid.porosity[c], free.grid.porosity[c]);
  }
  // The mapping's own checks are of the uncapped conductances.
  EXPECT_EQ(capped.transmissibility_error, free.transmissibility_error);
}

TEST(Zigzag, InclinedFracturesKeepTransmissibility) {
  for (double deg : {10.0, 30.0, 45.0}) {
    const Measured e = inclined(deg);
    EXPECT_LT(std::abs(e.error), kInclined) << deg << " deg";
    // The correction is what does it: without it the staircase is too long by
    // |cos| + |sin|, and T falls by 1 - 1 / (|cos| + |sin|): 14% at 10 deg, 27% at 30, 29% at 45.
    EXPECT_GT(std::abs(e.error_uncorrected), 0.1) << deg << " deg";
  }
}

TEST(Zigzag, PoreVolumeConserved) {
  auto g = spec(50);
  g.nz = 3;
  mapper::Matrix m;
  m.permeability = 1e-19;
  m.porosity = 0.05;
  std::vector<mapper::Segment> segs;
  for (int k = 0; k < 40; ++k) {
    const double a = 0.37 * k, r = 3 + 0.5 * (k % 7);
    mapper::Segment s{
        25 + 10 * std::cos(1.3 * k), 25 + 10 * std::sin(0.7 * k), 0, 0, 1e-4 * (1 + k % 5), 0, 0};
    s.x1 = std::clamp(s.x0 + r * std::cos(a), 0.0, 50.0);
    s.y1 = std::clamp(s.y0 + r * std::sin(a), 0.0, 50.0);
    s.conductivity = mapper::parallel_plate_conductivity(s.aperture);
    segs.push_back(s);
  }
  mapper::MapOptions o;
  o.height = 4.0;  // two of the three layers
  const auto r = mapper::map_zigzag(segs, g, m, o);
  double want = 0;
  for (const auto& s : segs) want += s.aperture * s.length() * o.height;
  // Independent recount from the porosity field.
  double got = 0;
  const double v = g.dx * g.dy * g.dz;
  for (int c = 0; c < r.grid.cells(); ++c) {
    if (!r.grid.fracture[c]) continue;
    // phi V = phi_m (V - V_f / phi_f) + V_f  =>  V_f = (phi - phi_m) V / (1 - phi_m / phi_f)
    got += (r.grid.porosity[c] - m.porosity) * v / (1 - m.porosity / o.fracture_porosity);
  }
  EXPECT_NEAR(got / want, 1.0, fracpipe::tol::kRoundOff);
  EXPECT_LT(r.pore_volume_error, fracpipe::tol::kRoundOff);
}

// Resistance sum(l / C) / h of a polyline (segments in order, each continuing the last)
// between the points nearest to pa and pb (m; mu = 1).
double polyline_resistance(const std::vector<mapper::Segment>& segs, std::array<double, 2> pa,
                           std::array<double, 2> pb, double h) {
  // Arc-length position of the point of the polyline nearest to p, and the resistance from
  // the start to there.
  auto locate = [&](std::array<double, 2> p) {
    double best = 1e300, r_at = 0, r = 0;
    for (const auto& s : segs) {
      const double L = s.length(), ux = (s.x1 - s.x0) / L, uy = (s.y1 - s.y0) / L;
      const double t = std::clamp((p[0] - s.x0) * ux + (p[1] - s.y0) * uy, 0.0, L);
      const double d = std::hypot(s.x0 + t * ux - p[0], s.y0 + t * uy - p[1]);
      if (d < best) {
        best = d;
        r_at = r + t / s.conductivity;
      }
      r += L / s.conductivity;
    }
    return r_at;
  };
  return std::abs(locate(pb) - locate(pa)) / h;
}

mapper::Segment seg(double x0, double y0, double x1, double y1, double b) {
  mapper::Segment s{x0, y0, x1, y1, b, 0, 0};
  s.conductivity = mapper::parallel_plate_conductivity(b);
  return s;
}

// Measured end-to-end T of a chain mapped on g (impermeable matrix), relative to the
// analytic resistance of the chain between the end cells' centres, minus 1.
double chain_error(const std::vector<mapper::Segment>& chain, const mapper::GridSpec& g,
                   bool path_correction = true) {
  mapper::Matrix m;
  m.permeability = 0;
  mapper::MapOptions o;
  o.path_correction = path_correction;
  const auto r = mapper::map_zigzag(chain, g, m, o);
  auto cell_of = [&](double x, double y) {
    return r.grid.index(static_cast<int>((x - g.x0) / g.dx), static_cast<int>((y - g.y0) / g.dy),
                        0);
  };
  // The cells the chain starts and ends in (a hair inside its end points: an end on a cell
  // face belongs to the cell the chain runs through).
  const auto& f = chain.front();
  const auto& l = chain.back();
  const double h = 1e-9 / f.length(), k = 1e-9 / l.length();
  const int a = cell_of(f.x0 + h * (f.x1 - f.x0), f.y0 + h * (f.y1 - f.y0));
  const int b = cell_of(l.x1 - k * (l.x1 - l.x0), l.y1 - k * (l.y1 - l.y0));
  const auto ca = r.grid.center(a), cb = r.grid.center(b);
  const double ref = 1.0 / polyline_resistance(chain, {ca[0], ca[1]}, {cb[0], cb[1]}, g.dz);
  EXPECT_LT(r.pore_volume_error, fracpipe::tol::kRoundOff);
  return end_to_end(r.grid, a, b) / ref - 1;
}

// fracsim writes one short segment per broken bond, many per cell. Pieces of one fracture
// in a cell are in series: a pinch (aperture / 10, C / 1000) over a tenth of a cell must
// dominate that cell, as it dominates the fracture. (The former length-weighted arithmetic
// mean gave that cell 0.9 C, i.e. no pinch at all.)
TEST(Zigzag, SegmentsSharingACellCombineInSeries) {
  auto g = spec(40);
  const double b = 1e-3, y = 10.5;
  std::vector<mapper::Segment> chain;
  for (int k = 0; k < 300; ++k) {
    const double x0 = 5.0 + 0.1 * k;
    chain.push_back(seg(x0, y, x0 + 0.1, y, k == 153 ? b / 10 : b));  // k = 153: in cell 20
  }
  mapper::Matrix m;
  m.permeability = 0;
  const auto r = mapper::map_zigzag(chain, g, m, {});
  const double C = mapper::parallel_plate_conductivity(b);
  const double want = 1.0 / (0.9 / C + 0.1 / (C / 1000));  // series over the cell, dx = 1
  EXPECT_NEAR(r.grid.kx[r.grid.index(20, 10, 0)] * g.dy / want, 1.0, fracpipe::tol::kRoundOff);
  EXPECT_NEAR(r.grid.kx[r.grid.index(19, 10, 0)] * g.dy / C, 1.0, fracpipe::tol::kRoundOff);
  // End to end the mapped fracture is the exact one (both end cells are whole cells).
  EXPECT_NEAR(chain_error(chain, g), 0.0, 1e-10);
}

// A nonplanar fracture whose segments wiggle inside each cell: 0.25 m segments at +-35
// degrees about a 30-degree axis, 150 m long. The staircase follows the axis, so the path
// correction must come from the axis (|cos 30| + |sin 30|), while the resistance is that of
// the longer wiggling path; per-segment factors (|cos 65| + |sin 65| etc.) would not.
TEST(Zigzag, SubCellWigglesKeepTransmissibility) {
  const auto g = spec(200);
  const double th = 30 * kPi / 180, dev = 35 * kPi / 180, l = 0.25;
  std::vector<mapper::Segment> chain;
  double x = 20.3, y = 20.6;
  for (int k = 0; k < 600 / std::cos(dev) / 1.0; ++k) {
    const double a = th + (k % 2 ? -dev : dev);
    const double aperture = 1e-3 * (1 + 0.5 * std::sin(0.05 * k));  // varies along it
    chain.push_back(seg(x, y, x + l * std::cos(a), y + l * std::sin(a), aperture));
    x = chain.back().x1;
    y = chain.back().y1;
  }
  const double e = chain_error(chain, g), e0 = chain_error(chain, g, false);
  std::printf(
      "wiggling fracture (+-35 deg about 30 deg): T error %+.4f (no path correction %+.4f)\n", e,
      e0);
  EXPECT_LT(std::abs(e), kInclined);
  EXPECT_GT(std::abs(e0), 0.1);  // the correction is still needed
}

// Distinct fractures in one cell add in parallel: two parallel fractures in the same row
// (the cell carries C1 + C2 everywhere, T = (C1 + C2) h / L exactly), and two fractures
// crossing at right angles (the crossing cell carries C1 + C2; each fracture's end-to-end T
// stays within 5%).
TEST(Zigzag, DistinctFracturesAddInParallel) {
  const auto g = spec(40);
  mapper::Matrix m;
  m.permeability = 0;
  const auto f1 = seg(5.5, 20.2, 35.5, 20.2, 1e-3), f2 = seg(5.5, 20.8, 35.5, 20.8, 2e-3);
  {
    const auto r = mapper::map_zigzag({f1, f2}, g, m, {});
    const double sum = f1.conductivity + f2.conductivity;
    for (int i = 5; i <= 35; ++i)
      EXPECT_NEAR(r.grid.kx[r.grid.index(i, 20, 0)] * g.dy / sum, 1.0, fracpipe::tol::kRoundOff);
    const double T = end_to_end(r.grid, r.grid.index(5, 20, 0), r.grid.index(35, 20, 0));
    EXPECT_NEAR(T / (sum * g.dz / 30.0), 1.0, fracpipe::tol::kRoundOff);
  }
  const auto fy = seg(20.5, 5.5, 20.5, 35.5, 2e-3);
  const auto r = mapper::map_zigzag({f1, fy}, g, m, {});
  const double sum = f1.conductivity + fy.conductivity;
  EXPECT_NEAR(r.grid.kx[r.grid.index(20, 20, 0)] * g.dy / sum, 1.0, fracpipe::tol::kRoundOff);
  EXPECT_NEAR(r.grid.ky[r.grid.index(20, 20, 0)] * g.dx / sum, 1.0, fracpipe::tol::kRoundOff);
  const double t1 = end_to_end(r.grid, r.grid.index(5, 20, 0), r.grid.index(35, 20, 0)) /
                    (f1.conductivity * g.dz / 30.0);
  const double t2 = end_to_end(r.grid, r.grid.index(20, 5, 0), r.grid.index(20, 35, 0)) /
                    (fy.conductivity * g.dz / 30.0);
  std::printf("crossing fractures: T / T_alone - 1 = %+.4f (x) and %+.4f (y)\n", t1 - 1, t2 - 1);
  EXPECT_LT(std::abs(t1 - 1), kInclined);
  EXPECT_LT(std::abs(t2 - 1), kInclined);
}

// A curved, nonplanar fracture: an arc of sagitta 20 m over a 120 m chord in 240 segments,
// aperture varying along it and a pinch (aperture x 0.3 over 1.5 m), end points on cell
// centres. Against the analytic h / sum(l / C) and against the same map on a 3x finer grid
// (whose cells have the same end points as centres), each within 5%.
TEST(Zigzag, CurvedFractureAgainstFineGrid) {
  const double xa = 40.5, xb = 160.5, yab = 60.5, sag = 20;
  const double half = 0.5 * (xb - xa), R = (half * half + sag * sag) / (2 * sag);
  const double xc = 0.5 * (xa + xb), yc = yab + sag - R;
  const double t0 = std::atan2(yab - yc, xa - xc), t1 = std::atan2(yab - yc, xb - xc);
  const int n = 240;
  std::vector<mapper::Segment> chain;
  for (int k = 0; k < n; ++k) {
    const double a = t0 + (t1 - t0) * k / n, b = t0 + (t1 - t0) * (k + 1) / n;
    double aperture = 1e-3 * (0.4 + 0.6 * std::sin(kPi * (k + 0.5) / n));
    if (k >= 70 && k < 73) aperture *= 0.3;
    chain.push_back(seg(xc + R * std::cos(a), yc + R * std::sin(a), xc + R * std::cos(b),
                        yc + R * std::sin(b), aperture));
  }
  chain.front().x0 = xa;  // exactly on the cell centres
  chain.front().y0 = chain.back().y1 = yab;
  chain.back().x1 = xb;
  mapper::GridSpec coarse;
  coarse.nx = 200;
  coarse.ny = 100;
  coarse.dx = coarse.dy = 1.0;
  coarse.dz = 2.0;
  mapper::GridSpec fine = coarse;
  fine.nx *= 3;
  fine.ny *= 3;
  fine.dx = fine.dy = 1.0 / 3;
  const double ec = chain_error(chain, coarse), ef = chain_error(chain, fine);
  const double rel = (1 + ec) / (1 + ef) - 1;  // same end points and analytic reference
  std::printf("curved fracture: T error %+.4f (1 m cells), %+.4f (1/3 m), coarse vs fine %+.4f\n",
              ec, ef, rel);
  EXPECT_LT(std::abs(ec), kInclined);
  EXPECT_LT(std::abs(ef), kInclined);
  EXPECT_LT(std::abs(rel), kInclined);
}

TEST(Zigzag, StaircaseIsFourConnected) {
  const auto g = spec(40);
  for (double deg : {0.0, 10.0, 30.0, 45.0, 60.0, 90.0, 135.0, 200.0}) {
    const double th = deg * kPi / 180;
    mapper::Segment s{20.2, 20.7, 20.2 + 15 * std::cos(th), 20.7 + 15 * std::sin(th), 1e-3, 0, 0};
    const auto p = mapper::rasterise(s, g);
    double len = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      len += p[k].length;
      if (k) {
        EXPECT_EQ(std::abs(p[k].i - p[k - 1].i) + std::abs(p[k].j - p[k - 1].j), 1);
      }
    }
    EXPECT_NEAR(len, 15.0, 1e-9);
  }
}

TEST(Planar, SameTransmissibilityAndCapacity) {
  const auto g = spec(60);
  // A kinked chain of three segments with different apertures.
  std::vector<mapper::Segment> segs = {{10.2, 30.1, 20.3, 31.4, 1e-3, 0, 0},
                                       {20.3, 31.4, 30.6, 29.8, 5e-4, 0, 0},
                                       {30.6, 29.8, 41.0, 30.9, 8e-4, 0, 0}};
  double res = 0, vol = 0;
  for (auto& s : segs) {
    s.conductivity = mapper::parallel_plate_conductivity(s.aperture);
    res += s.length() / s.conductivity;
    vol += s.aperture * s.length();
  }
  const auto p = mapper::planar_equivalent(segs, g);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].y0, p[0].y1);  // along x, the dominant axis
  const double Lp = 41.0 - 10.2;
  EXPECT_NEAR(p[0].length(), Lp, 1e-12);
  EXPECT_NEAR(p[0].conductivity / p[0].length() * res, 1.0, fracpipe::tol::kRoundOff);
  EXPECT_NEAR(p[0].aperture * p[0].length() / vol, 1.0, fracpipe::tol::kRoundOff);
  mapper::Matrix m;
  m.permeability = 0;
  const auto r = mapper::map_zigzag(p, g, m, {});
  EXPECT_LT(r.pore_volume_error, fracpipe::tol::kRoundOff);
  EXPECT_LT(r.transmissibility_error, fracpipe::tol::kRoundOff);
}

}  // namespace
