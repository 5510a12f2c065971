// Hard cases of the zigzag mapping (DESIGN 7 "Hard cases", issue 4): a fracture exactly
// along a grid line, through cell corners, shorter than a cell, touching the grid boundary,
// apertures of 1e-7 m and 1e-2 m, a nearly vertical fracture (89.9 degrees). Each must map
// without NaN or Inf, with physical porosities (0 < phi <= 1), the fracture pore volume
// conserved to round-off (recounted from the porosity field, not only the mapper's own
// report), and, where the fracture spans several cells, the end-to-end transmissibility of
// a steady two-point-flux solve within the 5% of verification_zigzag.cpp.
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Sparse>

#include "flow/builtin.hpp"
#include "mapper/mapping.hpp"
#include "support/tolerances.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInclined = 0.05;  // as verification_zigzag.cpp (issue 4)

mapper::GridSpec spec() {
  mapper::GridSpec g;
  g.nx = 40;
  g.ny = 30;
  g.dx = 1.0;
  g.dy = 0.8;
  g.nz = 2;
  g.dz = 1.5;
  return g;
}

mapper::Segment seg(double x0, double y0, double x1, double y1, double b) {
  mapper::Segment s{x0, y0, x1, y1, b, 0, 0};
  s.conductivity = mapper::parallel_plate_conductivity(b);
  return s;
}

// Steady flow over the fracture cells of layer 0 with p = 1 in cell a, 0 in cell b: flux
// out of a per unit pressure (mu = 1).
double end_to_end(const flow::Grid& g, int a, int b) {
  std::map<int, int> id;
  for (int c = 0; c < g.nx * g.ny; ++c)
    if (g.fracture[c]) id.emplace(c, static_cast<int>(id.size()));
  const int n = static_cast<int>(id.size());
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n);
  auto faces = [&](int c, auto&& f) {
    const int i = c % g.nx, j = c / g.nx;
    const int nb[4][3] = {{i - 1, j, 0}, {i + 1, j, 0}, {i, j - 1, 1}, {i, j + 1, 1}};
    for (const auto& q : nb) {
      if (q[0] < 0 || q[1] < 0 || q[0] >= g.nx || q[1] >= g.ny) continue;
      const int d = g.index(q[0], q[1], 0);
      if (g.fracture[d]) f(d, flow::face_transmissibility(g, std::min(c, d), q[2]));
    }
  };
  for (const auto& [c, r] : id) {
    if (c == a || c == b) {
      t.emplace_back(r, r, 1.0);
      rhs[r] = c == a ? 1.0 : 0.0;
      continue;
    }
    faces(c, [&](int d, double T) {
      t.emplace_back(r, r, T);
      t.emplace_back(r, id.at(d), -T);
    });
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu(A);
  EXPECT_EQ(lu.info(), Eigen::Success);
  const Eigen::VectorXd p = lu.solve(rhs);
  double q = 0;
  faces(a, [&](int d, double T) { q += T * (1.0 - p[id.at(d)]); });
  return q;
}

// Maps `segs`, checks the field and the pore volume; returns the map.
mapper::MapResult map_checked(const std::vector<mapper::Segment>& segs, const std::string& what,
                              mapper::GridSpec g = spec()) {
  mapper::Matrix m;
  m.permeability = 1e-25;  // 0.1 nD: even the 1e-7 m fracture (1e-22 m^2 / cell) dominates
  m.kz_ratio = 0.1;
  m.porosity = 0.05;
  mapper::MapOptions o;
  const auto r = mapper::map_zigzag(segs, g, m, o);
  EXPECT_GT(r.fracture_cells, 0) << what;
  long bad = 0;
  for (int c = 0; c < r.grid.cells(); ++c) {
    for (double v : {r.grid.kx[c], r.grid.ky[c], r.grid.kz[c]})
      bad += !(std::isfinite(v) && v >= 0);
    const double phi = r.grid.porosity[c];
    bad += !(std::isfinite(phi) && phi > 0 && phi <= 1);
  }
  EXPECT_EQ(bad, 0) << what << ": non-finite or unphysical k / phi";
  double want = 0;
  for (const auto& s : segs) want += s.aperture * s.length() * g.nz * g.dz;
  double got = 0, cell_pv = 0;
  const double v = g.dx * g.dy * g.dz;
  for (int c = 0; c < r.grid.cells(); ++c)
    if (r.grid.fracture[c]) {
      got += (r.grid.porosity[c] - m.porosity) * v / (1 - m.porosity / o.fracture_porosity);
      cell_pv += r.grid.porosity[c] * v;
    }
  // The porosity field holds the fracture's volume on top of the matrix pore volume of its
  // cells, so it is exact only to round-off of that pore volume (a 1 nm fracture: 1e-7 of
  // its own volume): the bound is absolute, kRoundOff x the cells' pore volume.
  EXPECT_LT(std::abs(got - want), fracpipe::tol::kRoundOff * cell_pv) << what;
  EXPECT_LT(r.pore_volume_error * want, fracpipe::tol::kRoundOff * cell_pv) << what;
  EXPECT_TRUE(std::isfinite(r.transmissibility_error)) << what;
  return r;
}

// End-to-end T of a single straight fracture between its end cells, relative to C h / L
// between the projections of the end cells' centres on it, minus 1.
double t_error(const mapper::MapResult& r, const mapper::Segment& s, const mapper::GridSpec& g) {
  auto cell = [&](double x, double y) {
    return r.grid.index(std::min(g.nx - 1, static_cast<int>(x / g.dx)),
                        std::min(g.ny - 1, static_cast<int>(y / g.dy)), 0);
  };
  const double L = s.length(), ux = (s.x1 - s.x0) / L, uy = (s.y1 - s.y0) / L;
  const int a = cell(s.x0 + 1e-9 * ux, s.y0 + 1e-9 * uy);
  const int b = cell(s.x1 - 1e-9 * ux, s.y1 - 1e-9 * uy);
  const auto ca = r.grid.center(a), cb = r.grid.center(b);
  const double l = (cb[0] - ca[0]) * ux + (cb[1] - ca[1]) * uy;
  return end_to_end(r.grid, a, b) / (s.conductivity * g.dz / l) - 1;  // one layer
}

TEST(MapperStability, FractureAlongAGridLine) {
  const auto g = spec();
  for (const auto& s : {seg(3.0, 8.0, 33.0, 8.0, 1e-3),       // y = 10 dy exactly
                        seg(12.0, 2.4, 12.0, 20.0, 1e-3)}) {  // x = 12 dx exactly
    const auto r = map_checked({s}, "along a grid line");
    const double e = t_error(r, s, g);
    std::printf("along a grid line: T error %+.2e\n", e);
    EXPECT_LT(std::abs(e), fracpipe::tol::kRoundOff);  // aligned: exact
  }
}

TEST(MapperStability, FractureThroughCellCorners) {
  mapper::GridSpec g = spec();
  g.dy = 1.0;
  const auto s = seg(5.0, 5.0, 25.0, 25.0, 1e-3);  // 45 degrees through 21 corners
  const auto r = map_checked({s}, "through cell corners", g);
  const double e = t_error(r, s, g);
  std::printf("through cell corners: T error %+.4f\n", e);
  EXPECT_LT(std::abs(e), kInclined);
}

TEST(MapperStability, FractureShorterThanACell) {
  map_checked({seg(10.2, 10.1, 10.3, 10.15, 1e-3)}, "inside one cell");
  // Ends a hair (1e-12 m) past a face: a zero-length piece in the next cell.
  map_checked({seg(10.5, 10.1, 11.0 + 1e-12, 10.1, 1e-3)}, "a hair past a face");
  map_checked({seg(10.5, 10.1, 10.5 + 1e-9, 10.1, 1e-3)}, "1 nm long");
}

TEST(MapperStability, FractureTouchingTheGridBoundary) {
  const auto g = spec();
  const double X = g.nx * g.dx, Y = g.ny * g.dy;
  const auto s = seg(0.0, 3.3, X, 17.1, 1e-3);  // from the left to the right boundary
  const auto r = map_checked({s}, "boundary to boundary");
  const double e = t_error(r, s, g);
  std::printf("boundary to boundary: T error %+.4f\n", e);
  EXPECT_LT(std::abs(e), kInclined);
  map_checked({seg(4.0, Y, 30.0, Y, 1e-3)}, "along the top boundary");
  map_checked({seg(X, 0.0, X, Y, 1e-3)}, "along the right boundary");
  map_checked({seg(0.0, 0.0, X, Y, 1e-3)}, "corner to corner");
}

TEST(MapperStability, ExtremeApertures) {
  const auto g = spec();
  for (double b : {1e-7, 1e-2}) {
    const auto s = seg(3.3, 4.1, 31.7, 19.9, b);
    const auto r = map_checked({s}, "aperture " + std::to_string(b));
    const double e = t_error(r, s, g);
    std::printf("aperture %.0e m: T error %+.4f\n", b, e);
    EXPECT_LT(std::abs(e), kInclined);
  }
  // Both in one cell: the pinch and the open fracture in parallel, no NaN.
  map_checked({seg(3.3, 4.1, 31.7, 19.9, 1e-7), seg(3.3, 4.5, 31.7, 20.3, 1e-2)}, "both");
}

TEST(MapperStability, NearlyVerticalFracture) {
  const auto g = spec();
  const double th = 89.9 * kPi / 180, L = 20;
  const auto s = seg(20.3, 2.1, 20.3 + L * std::cos(th), 2.1 + L * std::sin(th), 1e-3);
  const auto r = map_checked({s}, "89.9 degrees");
  const double e = t_error(r, s, g);
  std::printf("89.9 degrees: T error %+.4f\n", e);
  EXPECT_LT(std::abs(e), kInclined);
}

}  // namespace
