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
