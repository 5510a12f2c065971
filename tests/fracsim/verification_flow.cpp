// Darcy flow on the conjugate lattice against exact solutions (DESIGN 7): steady linear
// and radial flow return the input permeability, transient 1D diffusion follows erfc,
// a fixed-aperture crack carries b^3 / (12 mu), mass balance holds to round-off.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <vector>

#include "fracsim/crack.hpp"
#include "fracsim/flow_lattice.hpp"
#include "fracsim/mechanics.hpp"
#include "fracsim/run.hpp"
#include "support/tolerances.hpp"

using namespace fracsim;

namespace {

Packing packing(double w, double h, std::uint64_t seed) {
  PackingParams pp;
  pp.box = Box{0, 0, w, h};
  pp.r_min = 0.4;
  pp.r_max = 0.6;
  pp.seed = seed;
  return generate_packing(pp);
}

// Least-squares slope and intercept of y against x.
struct Line {
  double slope = 0, intercept = 0;
};
Line fit(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
    sxx += x[k] * x[k];
    sxy += x[k] * y[k];
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return {slope, (sy - slope * sx) / n};
}

// Hull of the lattice: its area and x extent give the mean height of the flow domain.
double hull_area(const FlowLattice& L) {
  double a = 0;
  for (const Pore& p : L.pore_list()) a += p.area;
  return a;
}

struct Extent {
  double x0, x1, y0, y1;
};
Extent extent(const Packing& p) {
  return {*std::min_element(p.x.begin(), p.x.end()), *std::max_element(p.x.begin(), p.x.end()),
          *std::min_element(p.y.begin(), p.y.end()), *std::max_element(p.y.begin(), p.y.end())};
}

// Fixed pressures on the pores within one mean particle diameter of the left and right
// container walls.
void fix_ends(const FlowLattice& L, FlowSolver& s, const Box& box, double d, double pl, double pr) {
  for (int k = 0; k < L.pores(); ++k) {
    if (L.pore(k).cx < box.x0 + d) s.fix_pressure(k, pl);
    if (L.pore(k).cx > box.x1() - d) s.fix_pressure(k, pr);
  }
}

// Conductance-weighted mean x of the fixed pores on the left that touch free pores: where
// the Dirichlet value sits (cell-centred scheme: at the fixed pores' centroids).
double left_boundary_x(const FlowLattice& L, const FlowSolver& s, double xmid) {
  double num = 0, den = 0;
  for (int t = 0; t < L.throats(); ++t) {
    const Throat& th = L.throat(t);
    if (s.is_fixed(th.a) == s.is_fixed(th.b)) continue;
    const int f = s.is_fixed(th.a) ? th.a : th.b;
    if (L.pore(f).cx > xmid) continue;
    num += L.conductance(t) * L.pore(f).cx;
    den += L.conductance(t);
  }
  return num / den;
}

double left_inflow(const FlowLattice& L, const FlowSolver& s, double xmid) {
  double q = 0;
  for (int k = 0; k < L.pores(); ++k)
    if (s.is_fixed(k) && L.pore(k).cx < xmid) q += s.fixed_inflow(k);
  return q;
}

}  // namespace

// (a) Steady linear flow, no-flow top and bottom. k_eff = Q mu / (A |dp/dx|), with dp/dx
// the least-squares gradient of the free pores at least 5 m from either fixed zone (so the
// uncertain position of the Dirichlet boundaries does not enter) and A = h x the mean
// height of the lattice (hull area / hull width: the lattice spans the particle centres,
// not the container).
TEST(FlowVerification, SteadyLinearFlowReturnsPermeability) {
  for (std::uint64_t seed : {1, 2}) {
    const Packing p = packing(40, 20, seed);
    FlowParams fp;
    fp.permeability = 1e-15;
    const FlowLattice L(p, fp);
    FlowSolver s(L);
    const Box box{0, 0, 40, 20};
    fix_ends(L, s, box, 1.0, 1e6, 0.0);
    const StepStats st = s.steady();
    std::vector<double> x, y;
    for (int k = 0; k < L.pores(); ++k)
      if (!s.is_fixed(k) && L.pore(k).cx > 6 && L.pore(k).cx < 34) {
        x.push_back(L.pore(k).cx);
        y.push_back(s.pressure()[k]);
      }
    const Line g = fit(x, y);
    const Extent e = extent(p);
    const double height = hull_area(L) / (e.x1 - e.x0);
    const double Q = left_inflow(L, s, 20);
    const double k_eff = Q * fp.viscosity / (height * fp.thickness * -g.slope);
    std::printf(
        "linear seed %d: %d pores, Q = %.6e m3/s, dp/dx = %.6e Pa/m, height %.3f m -> "
        "k_eff / k = %.4f; mass balance %.2e\n",
        static_cast<int>(seed), L.pores(), Q, g.slope, height, k_eff / fp.permeability,
        st.balance.relative_error());
    EXPECT_NEAR(k_eff / fp.permeability, 1.0, fracpipe::tol::kFlowPermeability);
    EXPECT_LT(st.balance.relative_error(), fracpipe::tol::kMassBalance);
  }
}

// (b) Steady radial flow from a central injection pore to a fixed-pressure circle of
// radius 18 m. Thiem: p(r) = p(R) + Q mu / (2 pi k h) ln(R / r), so k comes from the slope
// of p against ln r over 3 m < r < 14 m (away from the well pore and the boundary, whose
// effective radii are uncertain by a pore).
TEST(FlowVerification, SteadyRadialFlowMatchesThiem) {
  const Packing p = packing(40, 40, 3);
  FlowParams fp;
  fp.permeability = 2e-15;
  const FlowLattice L(p, fp);
  FlowSolver s(L);
  const double xc = 20, yc = 20, R = 18, Q = 1e-6;
  for (int k = 0; k < L.pores(); ++k)
    if (std::hypot(L.pore(k).cx - xc, L.pore(k).cy - yc) > R) s.fix_pressure(k, 0.0);
  const int well = L.locate(xc, yc);
  s.set_injection(well, Q);
  const StepStats st = s.steady();
  std::vector<double> lr, pr;
  for (int k = 0; k < L.pores(); ++k) {
    const double r = std::hypot(L.pore(k).cx - xc, L.pore(k).cy - yc);
    if (r > 3 && r < 14) {
      lr.push_back(std::log(r));
      pr.push_back(s.pressure()[k]);
    }
  }
  const Line g = fit(lr, pr);
  const double k_eff = -Q * fp.viscosity / (2 * M_PI * fp.thickness * g.slope);
  std::printf("radial: %d pores, %zu in the fit, k_eff / k = %.4f; mass balance %.2e\n", L.pores(),
              lr.size(), k_eff / fp.permeability, st.balance.relative_error());
  EXPECT_NEAR(k_eff / fp.permeability, 1.0, fracpipe::tol::kFlowPermeability);
  EXPECT_LT(st.balance.relative_error(), fracpipe::tol::kMassBalance);
}

// (c) Transient 1D diffusion: pressure step p0 at the left end of an 80 m x 12 m strip,
// no flow elsewhere, p(x, t) = p0 erfc((x - x_b) / (2 sqrt(D t))), D = k / (mu phi c_t).
// x_b = conductance-weighted mean centroid x of the fixed pores that touch free pores
// (in this cell-centred scheme the Dirichlet value sits at the fixed pores' centroids).
// Compared at 2 sqrt(D t) = 20 m: error norm = max |p - p_exact| / p0 over the interior
// free pores, those whose centroid is more than 1 m (a particle diameter) inside the
// lattice's top and bottom. The excluded row holds the flat triangles between nearly
// collinear wall particles (edges up to ~7 m, cos_normal ~ 0.01): weakly connected, they
// lag by up to 6-17% (printed) without affecting the interior. 800 backward-Euler steps;
// 1600 steps change the error by the amount printed (time discretisation).
TEST(FlowVerification, TransientDiffusionMatchesErfc) {
  const Packing p = packing(80, 12, 4);
  FlowParams fp;
  fp.permeability = 1e-15;
  fp.porosity = 0.1;
  fp.fluid_compressibility = 4.5e-10;
  fp.rock_compressibility = 5e-10;
  const FlowLattice L(p, fp);
  const double D = fp.permeability / (fp.viscosity * fp.porosity *
                                      (fp.fluid_compressibility + fp.rock_compressibility));
  const double p0 = 1e6, t_end = 100.0 / D;  // 2 sqrt(D t) = 20 m
  const Extent ext = extent(p);
  auto run = [&](int steps, double* mb_worst, double* edge_err) {
    FlowSolver s(L);
    for (int k = 0; k < L.pores(); ++k)
      if (L.pore(k).cx < 1.0) s.fix_pressure(k, p0);
    *mb_worst = 0;
    for (int n = 0; n < steps; ++n) {
      const StepStats st = s.step(t_end / steps);
      *mb_worst = std::max(*mb_worst, st.balance.relative_error());
    }
    const double xb = left_boundary_x(L, s, 40);
    double err = 0;
    for (int k = 0; k < L.pores(); ++k) {
      if (s.is_fixed(k)) continue;
      const double exact = p0 * std::erfc((L.pore(k).cx - xb) / (2 * std::sqrt(D * t_end)));
      const double e = std::abs(s.pressure()[k] - exact) / p0;
      const bool interior = L.pore(k).cy > ext.y0 + 1 && L.pore(k).cy < ext.y1 - 1;
      (interior ? err : *edge_err) = std::max(interior ? err : *edge_err, e);
    }
    return std::make_pair(err, xb);
  };
  double mb1 = 0, mb2 = 0, edge1 = 0, edge2 = 0;
  const auto [err, xb] = run(800, &mb1, &edge1);
  const auto [err2, xb2] = run(1600, &mb2, &edge2);
  (void)xb2;
  std::printf(
      "diffusion: %d pores, D = %.4g m2/s, x_b = %.3f m, interior max |p - p_exact| / p0 = "
      "%.4f (800 steps), %.4f (1600 steps); top/bottom row %.4f; worst step mass balance "
      "%.2e\n",
      L.pores(), D, xb, err, err2, edge1, std::max(mb1, mb2));
  EXPECT_LT(err, fracpipe::tol::kFlowDiffusion);
  EXPECT_LT(std::max(mb1, mb2), fracpipe::tol::kMassBalance);
}

// The straight crack of tests d, e2 and e3 across the 40 m x 20 m block; its rigid opening
// w (the particles above the line moved up by w/2, those below down by w/2); the bond of
// each throat, as the coupled run keeps it.
Crack straight_crack() {
  Crack c;
  c.cx = 20;
  c.cy = 10.05;
  c.half_length = 25;
  c.angle = 0.0;
  return c;
}
Eigen::VectorXd rigid_opening(const Packing& p, const Crack& c, double w) {
  Eigen::VectorXd u = Eigen::VectorXd::Zero(3 * static_cast<Eigen::Index>(p.size()));
  for (std::size_t i = 0; i < p.size(); ++i) u[3 * i + 1] = (p.y[i] > c.cy ? 0.5 : -0.5) * w;
  return u;
}
std::vector<int> throat_bonds(const FlowLattice& L) {
  std::vector<int> b(L.throats());
  for (int t = 0; t < L.throats(); ++t) b[t] = L.throat(t).bond;
  return b;
}

// (d) A straight crack of fixed aperture across the sample, matrix nearly impermeable.
// The crack's flow path is the chain of pores the crack line passes through, joined by
// the throats of the edges it crosses: cut_bonds gives the bonded ones; the crossing
// edges without a bond (pairs whose gap exceeded the bonding distance) are open too, else
// the chain would be interrupted by matrix throats. The pore centroids zig-zag about the
// line, so each crack throat represents the crack length between its pores measured along
// the crack (set_fracture_direction), and the pressure gradient is the slope of p against
// the position along the crack of the chain's free pores. Transmissivity per unit height
// = Q / (h |dp/ds|), against b^3 / (12 mu).
TEST(FlowVerification, CrackCarriesParallelPlateFlow) {
  const Packing p = packing(40, 20, 5);
  FlowParams fp;
  fp.permeability = 1e-21;
  FlowLattice L(p, fp);
  const Crack c = straight_crack();
  const auto cuts = cut_bonds(p, c);
  std::set<int> crack;
  for (const CrackCut& cut : cuts)
    if (L.throat_of_bond(cut.bond) >= 0) crack.insert(L.throat_of_bond(cut.bond));
  const std::size_t bonded = crack.size();
  for (int t : L.throats_crossing(-5, c.cy, 45, c.cy)) crack.insert(t);
  const double b = 2e-4;
  double zigzag = 0, along = 0;
  FlowLattice Lz(p, fp);  // same crack with the default length (centroid distance)
  for (int t : crack) {
    zigzag += L.throat(t).distance;
    Lz.set_aperture(t, b);
    L.set_aperture(t, b);
    L.set_fracture_direction(t, c.tx(), c.ty());
    along += L.fracture_length(t);
  }
  auto measure = [&](const FlowLattice& lat) {
    FlowSolver s(lat);
    fix_ends(lat, s, Box{0, 0, 40, 20}, 1.0, 1e6, 0.0);
    const StepStats st = s.steady();
    std::vector<double> x, y;
    std::set<int> chain;
    for (int t : crack) chain.insert({lat.throat(t).a, lat.throat(t).b});
    for (int k : chain)
      if (!s.is_fixed(k) && lat.pore(k).cx > 5 && lat.pore(k).cx < 35) {
        x.push_back(lat.pore(k).cx);
        y.push_back(s.pressure()[k]);
      }
    const Line g = fit(x, y);
    const double Q = left_inflow(lat, s, 20);
    return std::make_pair(Q / (fp.thickness * -g.slope), st.balance.relative_error());
  };
  const double exact = b * b * b / (12 * fp.viscosity);
  const auto [T, mb] = measure(L);
  const auto [Tz, mbz] = measure(Lz);
  std::printf(
      "crack: %zu crack throats (%zu bonded), zig-zag length / along-crack length = %.4f; "
      "transmissivity / (b^3 / 12 mu) = %.4f (along-crack lengths), %.4f (centroid "
      "distances); mass balance %.2e\n",
      crack.size(), bonded, zigzag / along, T / exact, Tz / exact, std::max(mb, mbz));
  EXPECT_NEAR(T / exact, 1.0, fracpipe::tol::kFlowCrack);
  EXPECT_LT(std::max(mb, mbz), fracpipe::tol::kMassBalance);
}

// (e2) The same crack opened by the mechanics instead (a rigid opening w), and the
// apertures and along-crack lengths derived from the displacements as the coupled run does
// (detail::update_apertures: each crack pair's relative displacement normal to the local
// crack, its length along it). The lattice crack must carry the parallel-plate flow of the
// opening it was given.
TEST(FlowVerification, CrackOpenedByDisplacementsCarriesParallelPlateFlow) {
  const Packing p = packing(40, 20, 5);
  Model m(p, MechParams{});
  const Crack c = straight_crack();
  open_crack(m, cut_bonds(p, c));
  const double w = 2e-4;
  const Eigen::VectorXd u = rigid_opening(p, c, w);
  FlowParams fp;
  fp.permeability = 1e-21;
  FlowLattice L(p, fp);
  const std::vector<int> throat_bond = throat_bonds(L);
  detail::update_apertures(m, u, L, throat_bond);
  std::set<int> chain;
  double bsum = 0, bmin = 1, cos_sum = 0;
  int open = 0;
  for (int t = 0; t < L.throats(); ++t)
    if (L.is_open(t)) {
      chain.insert({L.throat(t).a, L.throat(t).b});
      bsum += L.aperture(t);
      bmin = std::min(bmin, L.aperture(t));
      const Throat& th = L.throat(t);
      cos_sum += std::abs(p.y[th.j] - p.y[th.i]) /
                 std::hypot(p.x[th.j] - p.x[th.i], p.y[th.j] - p.y[th.i]);
      ++open;
    }
  ASSERT_GT(open, 60);
  FlowSolver s(L);
  fix_ends(L, s, Box{0, 0, 40, 20}, 1.0, 1e6, 0.0);
  const StepStats st = s.steady();
  std::vector<double> x, y;
  for (int k : chain)
    if (!s.is_fixed(k) && L.pore(k).cx > 5 && L.pore(k).cx < 35) {
      x.push_back(L.pore(k).cx);
      y.push_back(s.pressure()[k]);
    }
  const Line g = fit(x, y);
  const double T = left_inflow(L, s, 20) / (fp.thickness * -g.slope);
  const double exact = w * w * w / (12 * fp.viscosity);
  std::printf(
      "displaced crack: %d open throats, mean aperture / w = %.4f (min %.4f), mean |cos| of "
      "the pairs to the crack normal %.4f; transmissivity / (w^3 / 12 mu) = %.4f; mass "
      "balance %.2e\n",
      open, bsum / open / w, bmin / w, cos_sum / open, T / exact, st.balance.relative_error());
  EXPECT_NEAR(T / exact, 1.0, fracpipe::tol::kFlowCrack);
  EXPECT_LT(st.balance.relative_error(), fracpipe::tol::kMassBalance);
}

namespace {

// The straight crack of straight_crack() in a 40 m x 20 m packing, its bonds broken by the
// mechanics (not pre-cut), for the tests of which voids open (e3, e4).
struct BrokenStraightCrack {
  Packing p = packing(40, 20, 5);
  Model m{p, MechParams{}};
  Crack c = straight_crack();
  std::vector<CrackCut> cuts = cut_bonds(p, c);
  BrokenStraightCrack() {
    for (const CrackCut& cut : cuts) m.state[cut.bond] = BondState::kBroken;
  }
};

// A pore of a broken throat near x = 20 m (the crack's middle); -1 if none.
int broken_pore_near_middle(const FlowLattice& L, const std::vector<int>& throat_bond,
                            const Model& m) {
  for (int t = 0; t < L.throats(); ++t)
    if (throat_bond[t] >= 0 && m.state[throat_bond[t]] == BondState::kBroken &&
        std::abs(L.pore(L.throat(t).a).cx - 20) < 2)
      return L.throat(t).a;
  return -1;
}

}  // namespace

// (e3) Which cracks open their voids. The same rigidly opened crack, its bonds broken by
// the mechanics (not pre-cut): with no pore of it holding fluid it is a dry crack (a wall
// crack, a break away from the fracture), whose voids stay shut and only its broken
// throats open, since the voids' volume could only come from the few pores around them
// (measured: -240 MPa of suction ran a 21 000-disc scene away). Named as wet through one
// of its pores, the same crack opens its voids and carries its parallel-plate flow.
TEST(FlowVerification, OnlyCracksJoinedToFluidOpenTheirVoids) {
  BrokenStraightCrack b;
  const Packing& p = b.p;
  Model& m = b.m;
  const std::vector<CrackCut>& cuts = b.cuts;
  ASSERT_GT(cuts.size(), 30u);
  m.contacts_enabled = true;
  const double w = 2e-4;
  const Eigen::VectorXd u = rigid_opening(p, b.c, w);
  FlowParams fp;
  fp.permeability = 1e-21;
  FlowLattice L(p, fp);
  const std::vector<int> throat_bond = throat_bonds(L);
  auto count_open = [&](int& voids) {
    int open = 0;
    voids = 0;
    for (int t = 0; t < L.throats(); ++t)
      if (L.is_open(t)) {
        ++open;
        voids += throat_bond[t] < 0;
      }
    return open;
  };
  detail::update_apertures(m, u, L, throat_bond);
  int dry_voids = 0;
  const int dry_open = count_open(dry_voids);
  // A pore of the crack near its middle, named as holding fluid.
  const int wet = broken_pore_near_middle(L, throat_bond, m);
  ASSERT_GE(wet, 0);
  detail::update_apertures(m, u, L, throat_bond, {wet});
  int wet_voids = 0;
  const int wet_open = count_open(wet_voids);
  std::printf("dry crack: %d open throats, %d of them voids; wet: %d open, %d voids\n", dry_open,
              dry_voids, wet_open, wet_voids);
  // The crack runs wall to wall: a cut bond at a wall can be an edge of the lattice's hull
  // (the slivers there are peeled), with no throat; every other one is a throat.
  int cut_throats = 0;
  for (const CrackCut& cut : cuts) cut_throats += L.throat_of_bond(cut.bond) >= 0;
  EXPECT_GE(cut_throats + 2, static_cast<int>(cuts.size()));
  EXPECT_EQ(dry_voids, 0);
  EXPECT_EQ(dry_open, cut_throats);
  EXPECT_GT(wet_voids, 0);  // the straight crack crosses voids (test e2: 1e-7 of the flow
                            // without them)
  EXPECT_EQ(wet_open - wet_voids, cut_throats);
}

// (e4) A grain broken loose does not seal the fluid in (flow.loose_grain_aperture): the
// throats of a particle marked loose join the crack whatever its pairs do, and conduct at
// least as a fracture of the given aperture, while their volume stays the pairs' opening (the
// rule changes the conductance only, so it makes or loses no fluid). Here a disc next to
// the rigidly opened crack, away from it by one row, is marked loose.
TEST(FlowVerification, LooseGrainThroatsConductButAddNoVolume) {
  BrokenStraightCrack b;
  const Packing& p = b.p;
  Model& m = b.m;
  m.contacts_enabled = true;
  const Eigen::VectorXd u = rigid_opening(p, b.c, 2e-4);
  FlowParams fp;
  fp.permeability = 1e-21;
  fp.residual_aperture = 1e-5;
  const std::vector<int> wet = {};
  // The disc nearest (20, cy + 1.2) m: above the crack, its pairs not cut.
  int g = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::hypot(p.x[i] - 20, p.y[i] - b.c.cy - 1.2) <
        std::hypot(p.x[g] - 20, p.y[g] - b.c.cy - 1.2))
      g = static_cast<int>(i);
  std::vector<char> loose(p.size(), 0);
  loose[g] = 1;
  const double gap = 1e-2;
  FlowLattice plain(p, fp), lo(p, fp), tiny(p, fp);
  const std::vector<int> tb = throat_bonds(plain);
  detail::update_apertures(m, u, plain, tb, wet);
  detail::update_apertures(m, u, lo, tb, wet, nullptr, &loose, gap);
  detail::update_apertures(m, u, tiny, tb, wet, nullptr, &loose, 1e-9);
  int around = 0, opened = 0;
  for (int t = 0; t < lo.throats(); ++t) {
    const Throat& th = lo.throat(t);
    if (th.i != g && th.j != g) {  // every other throat as without the rule
      EXPECT_EQ(lo.is_open(t), plain.is_open(t)) << t;
      EXPECT_DOUBLE_EQ(lo.conductance(t), plain.conductance(t)) << t;
      continue;
    }
    ++around;
    opened += !plain.is_open(t);
    ASSERT_TRUE(lo.is_open(t)) << t;
    EXPECT_GE(lo.conductance(t),
              gap * gap * gap * fp.thickness / (12 * fp.viscosity * lo.fracture_length(t)))
        << t;
  }
  // The volume: that of the opened throats' own openings (plus the residual aperture),
  // whatever the aperture the rule gives their conductance.
  EXPECT_DOUBLE_EQ(lo.total_fracture_volume(), tiny.total_fracture_volume());
  EXPECT_GT(lo.total_fracture_volume(), plain.total_fracture_volume());
  std::printf(
      "loose disc %d: %d throats, %d opened by the rule; fracture volume %.6g m3 (without "
      "the rule %.6g)\n",
      g, around, opened, lo.total_fracture_volume(), plain.total_fracture_volume());
  EXPECT_GE(around, 4);
  EXPECT_GE(opened, 4);
}

// (e4) Voids kept open within a time step (flow.voids_stay_open). The wet crack of (e3)
// opens its voids and flags them; when the crack closes again (u = 0) the flagged voids
// stay open at the residual aperture (no opening of their own), while without the flags
// only the broken throats stay. This is what keeps a coupling iteration from switching a
// branch of voids on and off from one pass to the next.
TEST(FlowVerification, VoidsFlaggedInAStepStayOpenWhenTheirPairCloses) {
  BrokenStraightCrack b;
  const Packing& p = b.p;
  const Model& m = b.m;
  ASSERT_GT(b.cuts.size(), 30u);
  const Eigen::VectorXd u_open = rigid_opening(p, b.c, 2e-4);
  const Eigen::VectorXd u_shut = Eigen::VectorXd::Zero(u_open.size());
  FlowParams fp;
  fp.permeability = 1e-21;
  FlowLattice L(p, fp);
  const std::vector<int> throat_bond = throat_bonds(L);
  const int wet = broken_pore_near_middle(L, throat_bond, m);
  ASSERT_GE(wet, 0);
  auto open_voids = [&] {
    int voids = 0;
    for (int t = 0; t < L.throats(); ++t) voids += L.is_open(t) && throat_bond[t] < 0;
    return voids;
  };
  std::vector<char> keep(L.throats(), 0);
  detail::update_apertures(m, u_open, L, throat_bond, {wet}, &keep);
  const int opened = open_voids();
  const long flagged = std::count(keep.begin(), keep.end(), 1);
  ASSERT_GT(opened, 0);
  EXPECT_EQ(flagged, opened);
  detail::update_apertures(m, u_shut, L, throat_bond, {wet}, &keep);
  const int kept = open_voids();
  double largest_opening = 0;
  for (int t = 0; t < L.throats(); ++t)
    if (keep[t]) largest_opening = std::max(largest_opening, L.aperture(t));
  detail::update_apertures(m, u_shut, L, throat_bond, {wet});
  const int unkept = open_voids();
  std::printf("voids: %d opened and flagged; with the crack shut %d stay (flags) / %d (none)\n",
              opened, kept, unkept);
  EXPECT_EQ(kept, opened);
  EXPECT_EQ(largest_opening, 0.0);  // open at the residual aperture only
  EXPECT_EQ(std::count(keep.begin(), keep.end(), 1), flagged);
  EXPECT_EQ(unkept, 0);
}

// (e5) A cluster's fracture follows the fluid through voids (summary.json "fractures"). A
// broken crack from x = 25 m to the sample's end and a source at x = 10 m on its line,
// farther from any cracked bond than the 4 r_max that seeds a source: alone, the crack is
// no one's. Joined to the source by a stretch of wet voids at the end of the run
// (r.wet_voids; here the pairs the line crosses between x = 10 and 25 m), it is the
// source's: its broken bonds and length, not the voids', are what is reported (measured on
// a six-cluster scene with flow.voids_stay_open: a 41.5 m crack was reported as 2.9 m).
TEST(FlowVerification, FractureOfASourceFollowsItsWetVoids) {
  BrokenStraightCrack b;
  const Packing& p = b.p;
  Model& m = b.m;
  std::vector<std::array<int, 2>> bridge;
  long broken = 0;
  double lo = 1e300, hi = -1e300;
  for (const CrackCut& cut : b.cuts) {
    const Bond& bd = p.bonds[cut.bond];
    const double x = 0.5 * (p.x[bd.i] + p.x[bd.j]);
    if (x < 25) {
      m.state[cut.bond] = BondState::kIntact;
      if (x > 10) bridge.push_back({bd.i, bd.j});
    } else {
      ++broken;
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  ASSERT_GT(broken, 10);
  ASSERT_GT(bridge.size(), 10u);
  Scene scene;
  scene.packing.r_max = 0.6;
  RunResult r;
  r.packing = p;
  r.sources = {{"S", 10.0, b.c.cy}};
  const Eigen::VectorXd u = rigid_opening(p, b.c, 2e-4);
  const nlohmann::json alone = detail::fracture_summary(scene, r, m, u);
  r.wet_voids = bridge;
  const nlohmann::json joined = detail::fracture_summary(scene, r, m, u);
  std::printf(
      "crack %.2f-%.2f m, %ld broken bonds; alone: %s broken, %.2f m; through %zu voids: "
      "%s broken, %.2f m\n",
      lo, hi, broken, alone[0]["broken_bonds"].dump().c_str(), alone[0]["length_m"].get<double>(),
      bridge.size(), joined[0]["broken_bonds"].dump().c_str(), joined[0]["length_m"].get<double>());
  EXPECT_EQ(alone[0]["broken_bonds"].get<long>(), 0);
  EXPECT_EQ(joined[0]["broken_bonds"].get<long>(), broken);
  // The broken bonds' midpoints span lo..hi along x (the crack is straight along x).
  EXPECT_NEAR(joined[0]["length_m"].get<double>(), hi - lo, 0.05 * (hi - lo));
  // Largest opening along a broken pair's axis: 2e-4 m times the cosine of the most nearly
  // normal pair's tilt (within 1%).
  EXPECT_NEAR(joined[0]["max_aperture_m"].get<double>(), 2e-4, 2e-6);
}

// (f) Contrast 1e12 and more: nanodarcy matrix (1e-21 m^2) with an open fracture of
// aperture 1 mm (k_f = b^2/12 = 8e-8 m^2), injection into the fracture while it grows
// (throats open and apertures widen every step, so the fracture-volume sink and the
// rank-1 updates are exercised), far boundary fixed. Every step stays finite and balanced.
TEST(FlowVerification, MassBalanceWithExtremeContrast) {
  const Packing p = packing(40, 20, 6);
  FlowParams fp;
  fp.permeability = 1e-21;
  fp.porosity = 0.05;
  fp.residual_aperture = 1e-5;
  FlowLattice L(p, fp);
  const std::vector<int> crack = L.throats_crossing(2, 10.05, 38, 10.05);
  ASSERT_GT(crack.size(), 40u);
  FlowSolver s(L);
  for (int k = 0; k < L.pores(); ++k) {
    const Pore& q = L.pore(k);
    if (q.cx < 1 || q.cx > 39 || q.cy < 1 || q.cy > 19) s.fix_pressure(k, 0.0);
  }
  const int mid = static_cast<int>(crack.size() / 2);
  s.set_injection(L.throat(crack[mid]).a, 1e-3);
  double worst = 0, pmax = 0;
  int updated = 0, refactored = 0;
  const int steps = 200;
  for (int n = 0; n < steps; ++n) {
    // The fracture grows one throat each way per step from the middle, apertures grow.
    const int half = std::min(mid, n / 2 + 1);
    for (int m = mid - half; m <= mid + half && m < static_cast<int>(crack.size()); ++m)
      L.set_aperture(crack[m], 1e-3 * (1 + 0.001 * n));
    const StepStats st = s.step(1.0);
    worst = std::max(worst, st.balance.relative_error());
    updated += st.rank1_updates > 0;
    refactored += st.refactored;
    for (double v : s.pressure()) {
      ASSERT_TRUE(std::isfinite(v));
      pmax = std::max(pmax, v);
    }
  }
  double gmin = 1e300, gmax = 0;
  for (int t = 0; t < L.throats(); ++t) {
    gmin = std::min(gmin, L.conductance(t));
    gmax = std::max(gmax, L.conductance(t));
  }
  EXPECT_GT(gmax / gmin, 1e12);
  const MassBalance& tot = s.cumulative();
  std::printf(
      "contrast: conductance max / min = %.2g, %d steps (%d with rank-1 updates, %d "
      "refactorisations), worst step mass "
      "balance %.2e, cumulative %.2e (injected %.4g, stored %.4g, fracture %.4g, leaked "
      "%.4g m3), max p %.4g Pa\n",
      gmax / gmin, steps, updated, refactored, worst, tot.relative_error(), tot.injected,
      tot.stored, tot.fracture, tot.leaked, pmax);
  EXPECT_LT(worst, fracpipe::tol::kMassBalance);
  EXPECT_LT(tot.relative_error(), fracpipe::tol::kMassBalance);
  EXPECT_GT(tot.fracture, 0.0);
}

// (g) Linked pores (a wellbore feeding several perforations) are one unknown: the same
// as joining them by throats of (almost) infinite conductance. Left strip linked and fed
// by one source, right strip fixed: the steady pressures agree with a lattice whose strip
// throats are open 1 cm cracks (b^3 h / (12 mu L) ~ 2e-4 against the matrix's k h / mu =
// 1e-12: the reference itself keeps a small pressure drop along the strip; with 1 mm cracks
// the difference was 6e-6, ten times larger), the strip shares one pressure, and transient
// steps keep the balance.
TEST(FlowVerification, LinkedPoresActAsOneUnknown) {
  const Packing p = packing(40, 20, 8);
  FlowParams fp;
  fp.permeability = 1e-15;
  FlowLattice L(p, fp), Lref(p, fp);
  std::vector<int> strip;
  for (int k = 0; k < L.pores(); ++k)
    if (L.pore(k).cx < 3) strip.push_back(k);
  ASSERT_GT(strip.size(), 10u);
  const std::set<int> in(strip.begin(), strip.end());
  for (int t = 0; t < Lref.throats(); ++t)
    if (in.count(Lref.throat(t).a) && in.count(Lref.throat(t).b)) Lref.set_aperture(t, 1e-2);
  auto setup = [&](const FlowLattice& lat, FlowSolver& s) {
    for (int k = 0; k < lat.pores(); ++k)
      if (lat.pore(k).cx > 37) s.fix_pressure(k, 0.0);
    s.set_injection(strip[strip.size() / 2], 1e-6);
  };
  FlowSolver s(L), sref(Lref);
  setup(L, s);
  setup(Lref, sref);
  s.link_pores(strip);
  const StepStats st = s.steady();
  sref.steady();
  double pmax = 0, diff = 0, spread = 0;
  for (int k = 0; k < L.pores(); ++k) {
    pmax = std::max(pmax, std::abs(sref.pressure()[k]));
    diff = std::max(diff, std::abs(s.pressure()[k] - sref.pressure()[k]));
  }
  for (int k : strip) spread = std::max(spread, std::abs(s.pressure()[k] - s.pressure()[strip[0]]));
  double worst = st.balance.relative_error();
  for (int n = 0; n < 20; ++n) worst = std::max(worst, s.step(10.0).balance.relative_error());
  std::printf(
      "linked: %zu pores as one unknown; max |p - p_ref| / max p = %.2e; spread in the group "
      "%.2e Pa; worst balance %.2e\n",
      strip.size(), diff / pmax, spread, worst);
  EXPECT_LT(diff / pmax, 1e-7);  // measured 6e-9; 6e-6 with 1 mm reference cracks
  EXPECT_LE(spread, 1e-12 * pmax);
  EXPECT_LT(worst, fracpipe::tol::kMassBalance);
}
