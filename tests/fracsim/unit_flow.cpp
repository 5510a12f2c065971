// Conjugate flow lattice (fracsim/flow_lattice.hpp): geometry, conductances, fluid forces,
// factor updates and mass balance on a small packing.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <vector>

#include "common/error.hpp"
#include "fracsim/crack.hpp"
#include "fracsim/flow_lattice.hpp"
#include "support/tolerances.hpp"

using namespace fracsim;

namespace {

const Packing& small_packing() {
  static const Packing p = [] {
    PackingParams pp;
    pp.box = Box{0, 0, 15, 15};
    pp.seed = 7;
    return generate_packing(pp);
  }();
  return p;
}

// Shoelace area of the hull polygon from its edges (each edge oriented by its outward
// normal, so the sum of x_mid . n l is twice the area).
double hull_area(const FlowLattice& L, const Packing& p) {
  double a = 0;
  for (const HullEdge& e : L.hull())
    a += 0.5 * e.length * (e.nx * 0.5 * (p.x[e.i] + p.x[e.j]) + e.ny * 0.5 * (p.y[e.i] + p.y[e.j]));
  return a;
}

// Largest pressure difference between two solvers of the same lattice, relative to the
// largest pressure of the second.
double relative_pressure_difference(const FlowSolver& a, const FlowSolver& b) {
  double diff = 0, mag = 0;
  for (std::size_t k = 0; k < b.pressure().size(); ++k) {
    diff = std::max(diff, std::abs(a.pressure()[k] - b.pressure()[k]));
    mag = std::max(mag, std::abs(b.pressure()[k]));
  }
  return mag > 0 ? diff / mag : diff;
}

// Nanodarcy matrix with a line of throats across it (the crack to open) and two solvers on
// it, each injecting at the crack's middle with pore 0 held at zero.
struct CrackPair {
  FlowLattice L;
  std::vector<int> crack;
  FlowSolver a, b;
  CrackPair(const FlowSolverOptions& oa, const FlowSolverOptions& ob)
      : L(small_packing(),
          [] {
            FlowParams fp;
            fp.permeability = 1e-20;
            return fp;
          }()),
        crack(L.throats_crossing(1, 7.3, 14, 7.3)),
        a(L, oa),
        b(L, ob) {
    for (FlowSolver* s : {&a, &b}) {
      s->set_injection(L.throat(crack[crack.size() / 2]).a, 1e-5);
      s->fix_pressure(0, 0.0);
    }
  }
};

}  // namespace

TEST(FlowLattice, TopologyMatchesDelaunayCounts) {
  const Packing& p = small_packing();
  const FlowLattice L(p);
  const int n = static_cast<int>(p.size()), h = static_cast<int>(L.hull().size());
  // Planar triangulation of n points with h hull vertices (no collinear hull points).
  EXPECT_EQ(L.pores(), 2 * n - 2 - h);
  EXPECT_EQ(L.throats() + h, 3 * n - 3 - h);
  double area = 0;
  for (const Pore& q : L.pore_list()) {
    EXPECT_GT(q.area, 0.0);
    area += q.area;
  }
  EXPECT_NEAR(area, hull_area(L, p), 1e-10 * area);
  std::set<std::pair<int, int>> pairs;
  int bonded = 0;
  for (int t = 0; t < L.throats(); ++t) {
    const Throat& th = L.throat(t);
    EXPECT_LT(th.a, th.b);
    EXPECT_LT(th.i, th.j);
    EXPECT_GT(th.cos_normal, 0.0);
    EXPECT_LE(th.cos_normal, 1.0 + 1e-12);
    EXPECT_TRUE(pairs.insert({th.i, th.j}).second);
    if (th.bond >= 0) {
      ++bonded;
      EXPECT_EQ(p.bonds[th.bond].i, th.i);
      EXPECT_EQ(p.bonds[th.bond].j, th.j);
      EXPECT_EQ(L.throat_of_bond(th.bond), t);
    }
    // Both pores have the edge among their vertices.
    for (int k : {th.a, th.b}) {
      const auto& v = L.pore(k).v;
      EXPECT_TRUE(std::count(v.begin(), v.end(), th.i) && std::count(v.begin(), v.end(), th.j));
    }
  }
  EXPECT_GT(bonded, L.throats() / 2);
  // Same packing, same numbering.
  const FlowLattice L2(p);
  ASSERT_EQ(L2.throats(), L.throats());
  for (int t = 0; t < L.throats(); ++t) EXPECT_EQ(L2.throat(t).a, L.throat(t).a);
}

TEST(FlowLattice, ConductanceAndStorageFormulas) {
  FlowParams fp;
  fp.permeability = 2e-15;
  fp.viscosity = 2e-3;
  fp.thickness = 3;
  fp.porosity = 0.2;
  fp.fluid_compressibility = 1e-9;
  fp.rock_compressibility = 2e-9;
  fp.residual_aperture = 1e-5;
  FlowLattice L(small_packing(), fp);
  const int t = L.throats() / 2;
  const Throat& th = L.throat(t);
  const double gm = 2e-15 * th.length * th.cos_normal * 3 / (2e-3 * th.distance);
  EXPECT_NEAR(L.conductance(t), gm, 1e-14 * gm);
  const double s0 = L.storage(th.a);
  EXPECT_NEAR(s0, 0.2 * L.pore(th.a).area * 3 * 3e-9, 1e-14 * s0);
  L.set_aperture(t, 1e-4);
  const double b = 1e-4 + 1e-5;
  const double gf = b * b * b * 3 / (12 * 2e-3 * th.distance);
  EXPECT_NEAR(L.conductance(t), gm + gf, 1e-12 * gf);
  EXPECT_NEAR(L.fracture_volume(th.a), 0.5 * b * th.distance * 3, 1e-18);
  EXPECT_NEAR(L.storage(th.a), s0 + 0.5 * b * th.distance * 3 * 1e-9, 1e-12 * s0);
  L.set_fracture_direction(t, th.ny, -th.nx);  // along the edge: floored at 1e-3 distance
  EXPECT_GE(L.fracture_length(t), 1e-3 * th.distance);
  L.close(t);
  EXPECT_NEAR(L.conductance(t), gm, 1e-14 * gm);
  EXPECT_EQ(L.fracture_volume(th.a), 0.0);
}

// (e) Uniform pressure: an interior particle feels nothing; the hull particles are pushed
// outward with p x length x h per hull edge. Checks: total force zero, the virial
// sum F_i . x_i = 2 p h A_hull (the divergence theorem for the perimeter load), and the
// x force on the particles right of the centre = p h x the height of the hull at the
// centre (the midpoints of the two hull edges straddling it), all to round-off.
TEST(FlowLattice, UniformPressureGivesNoInteriorForce) {
  const Packing& p = small_packing();
  FlowParams fp;
  fp.thickness = 2;
  const FlowLattice L(p, fp);
  const double P = 3e7;
  const std::vector<double> f = L.fluid_forces(std::vector<double>(L.pores(), P));
  std::set<int> hull;
  for (const HullEdge& e : L.hull()) hull.insert({e.i, e.j});
  const double scale = P * 1.0 * fp.thickness;  // p x particle diameter x h
  double fx = 0, fy = 0, virial = 0, right = 0;
  const double xc = 7.5;
  for (int i = 0; i < L.particles(); ++i) {
    if (!hull.count(i)) {
      EXPECT_LE(std::hypot(f[2 * i], f[2 * i + 1]), fracpipe::tol::kRoundOff * scale);
    }
    fx += f[2 * i];
    fy += f[2 * i + 1];
    virial += f[2 * i] * p.x[i] + f[2 * i + 1] * p.y[i];
    if (p.x[i] > xc) right += f[2 * i];
  }
  const double perimeter_load = P * fp.thickness * 60;  // ~ p h x perimeter
  EXPECT_LE(std::abs(fx), fracpipe::tol::kRoundOff * perimeter_load);
  EXPECT_LE(std::abs(fy), fracpipe::tol::kRoundOff * perimeter_load);
  const double A = hull_area(L, p);
  EXPECT_NEAR(virial, 2 * P * fp.thickness * A, fracpipe::tol::kRoundOff * P * fp.thickness * A);
  double ytop = -1e9, ybot = 1e9;
  for (const HullEdge& e : L.hull())
    if ((p.x[e.i] > xc) != (p.x[e.j] > xc)) {
      const double ym = 0.5 * (p.y[e.i] + p.y[e.j]);
      ytop = std::max(ytop, ym);
      ybot = std::min(ybot, ym);
    }
  EXPECT_NEAR(right, P * fp.thickness * (ytop - ybot), fracpipe::tol::kRoundOff * perimeter_load);
  EXPECT_GT(ytop - ybot, 13.0);  // ~ the box height less a particle diameter
}

// One pressurised pore pushes its three particles outward: the two edges at vertex v
// add up to -(length x outward normal) of the opposite edge, so v gets p h l_opp / 2
// directed away from the opposite edge, i.e. away from the pore.
TEST(FlowLattice, PressurisedPorePushesItsParticlesOutward) {
  const Packing& p = small_packing();
  const FlowLattice L(p);
  const int k = L.locate(7.5, 7.5);
  std::vector<double> pr(L.pores(), 0.0);
  pr[k] = 1e6;
  const std::vector<double> f = L.fluid_forces(pr);
  const Pore& q = L.pore(k);
  for (int c = 0; c < 3; ++c) {
    const int v = q.v[c], o1 = q.v[(c + 1) % 3], o2 = q.v[(c + 2) % 3];
    const double lopp = std::hypot(p.x[o2] - p.x[o1], p.y[o2] - p.y[o1]);
    const double fv = std::hypot(f[2 * v], f[2 * v + 1]);
    EXPECT_NEAR(fv, 0.5 * 1e6 * lopp, 1e-9 * fv);
    EXPECT_GT(f[2 * v] * (p.x[v] - q.cx) + f[2 * v + 1] * (p.y[v] - q.cy), 0.0);
  }
  for (int i = 0; i < L.particles(); ++i)
    if (i != q.v[0] && i != q.v[1] && i != q.v[2]) {
      EXPECT_EQ(f[2 * i], 0.0);
      EXPECT_EQ(f[2 * i + 1], 0.0);
    }
}

TEST(FlowLattice, ThroatsCrossingIncludesCutBonds) {
  const Packing& p = small_packing();
  const FlowLattice L(p);
  Crack c;
  c.cx = 7.5;
  c.cy = 7.3;
  c.half_length = 4;
  c.angle = 0.4;
  const auto cuts = cut_bonds(p, c);
  const auto cross = L.throats_crossing(c.cx - 4 * c.tx(), c.cy - 4 * c.ty(), c.cx + 4 * c.tx(),
                                        c.cy + 4 * c.ty());
  const std::set<int> cs(cross.begin(), cross.end());
  ASSERT_FALSE(cuts.empty());
  for (const CrackCut& cut : cuts) {
    const int t = L.throat_of_bond(cut.bond);
    if (t >= 0) {
      EXPECT_TRUE(cs.count(t)) << "bond " << cut.bond;
    }
  }
  // The crossing throats form a chain: consecutive ones share a pore.
  for (std::size_t k = 1; k < cross.size(); ++k) {
    const Throat &u = L.throat(cross[k - 1]), &v = L.throat(cross[k]);
    EXPECT_TRUE(u.a == v.a || u.a == v.b || u.b == v.a || u.b == v.b);
  }
}

// Rank-1 updates of the LDL' factor give the same pressures as refactorisations.
TEST(FlowSolver, UpdatesAgreeWithRefactorisation) {
  FlowSolverOptions up, re;
  up.max_rank1_updates = 1000;
  re.max_rank1_updates = 0;
  CrackPair c(up, re);
  FlowLattice& L = c.L;
  const std::vector<int>& crack = c.crack;
  FlowSolver &a = c.a, &b = c.b;
  ASSERT_GT(crack.size(), 10u);
  int updated = 0;
  for (std::size_t n = 0; n < crack.size(); ++n) {
    L.set_aperture(crack[n], 1e-4 * (1 + n % 3));  // opens, and changes earlier ones
    if (n > 2) L.set_aperture(crack[n - 2], 5e-5);
    const StepStats sa = a.step(10.0), sb = b.step(10.0);
    updated += sa.rank1_updates > 0;
    EXPECT_EQ(sb.rank1_updates, 0);
    EXPECT_LE(relative_pressure_difference(a, b), fracpipe::tol::kFactorAgreement) << "step " << n;
    EXPECT_LT(sa.balance.relative_error(), fracpipe::tol::kMassBalance);
    EXPECT_LT(sb.balance.relative_error(), fracpipe::tol::kMassBalance);
  }
  EXPECT_GE(updated, static_cast<int>(crack.size()) - 1);
}

// A stale factor (changes of at most stale_tolerance left out) plus refinement on the exact
// residual gives the pressures of the exact factor: the fracture apertures drift by a few
// per cent per step, as they do between coupling passes, and the new throats go in exactly.
TEST(FlowSolver, StaleFactorAgreesWithExactFactor) {
  FlowSolverOptions stale, exact;
  stale.stale_tolerance = 0.1;
  CrackPair c(stale, exact);
  FlowLattice& L = c.L;
  const std::vector<int>& crack = c.crack;
  FlowSolver &a = c.a, &b = c.b;
  ASSERT_GT(crack.size(), 10u);
  for (int t : crack) L.set_aperture(t, 1e-4);
  a.step(10.0), b.step(10.0);
  int stale_steps = 0, fallbacks = 0, refactored = 0, exact_refactored = 0;
  for (int n = 1; n <= 30; ++n) {
    // Every throat of the crack opens by 1-3% per step (cubic: 3-9% in conductance); every
    // fifth step one of them doubles (an update the factor must take).
    for (std::size_t k = 0; k < crack.size(); ++k)
      L.set_aperture(crack[k], L.aperture(crack[k]) * (1 + 0.01 * (1 + (n + k) % 3)));
    if (n % 5 == 0)
      L.set_aperture(crack[n % crack.size()], 2 * L.aperture(crack[n % crack.size()]));
    const StepStats sa = a.step(10.0), sb = b.step(10.0);
    stale_steps += sa.stale_entries > 0;
    fallbacks += sa.stale_fallback;
    refactored += sa.refactored;
    exact_refactored += sb.refactored;
    EXPECT_EQ(sb.stale_entries, 0);
    EXPECT_LE(relative_pressure_difference(a, b), fracpipe::tol::kFactorAgreement) << "step " << n;
    EXPECT_LT(sa.balance.relative_error(), fracpipe::tol::kMassBalance) << "step " << n;
  }
  // The drift stays out of the factor in half the steps (measured 15 of 30), which then
  // need no refactorisation, and never needs the exact fallback (the contraction bound).
  std::printf("stale steps %d, refactorisations %d (exact factor: %d)\n", stale_steps, refactored,
              exact_refactored);
  EXPECT_GE(stale_steps, 10);
  EXPECT_EQ(fallbacks, 0);
  EXPECT_LE(refactored, exact_refactored - 10);
}

// The fallback of the stale factor: with a tolerance so loose that every change stays out
// of the factor, a crack whose conductance jumps 1000x per step leaves the refinement
// without contraction; the step must notice, refactor exactly from the start pressures and
// give the exact pressures and a balance at round-off.
TEST(FlowSolver, StaleFactorFallsBackToAnExactOne) {
  FlowSolverOptions stale, exact;
  stale.stale_tolerance = 1e12;
  CrackPair c(stale, exact);
  FlowLattice& L = c.L;
  const std::vector<int>& crack = c.crack;
  FlowSolver &a = c.a, &b = c.b;
  ASSERT_GT(crack.size(), 10u);
  for (int t : crack) L.set_aperture(t, 1e-5);
  a.step(10.0), b.step(10.0);
  int fallbacks = 0;
  for (int n = 1; n <= 3; ++n) {
    for (int t : crack) L.set_aperture(t, L.aperture(t) * 10);  // 1e3 in conductance
    const StepStats sa = a.step(10.0), sb = b.step(10.0);
    fallbacks += sa.stale_fallback;
    std::printf("step %d: stale entries %d, fallback %d, refinements %d\n", n, sa.stale_entries,
                sa.stale_fallback, sa.refinements);
    EXPECT_EQ(sb.stale_fallback, false);
    EXPECT_LE(relative_pressure_difference(a, b), fracpipe::tol::kFactorAgreement) << "step " << n;
    EXPECT_LT(sa.balance.relative_error(), fracpipe::tol::kMassBalance) << "step " << n;
  }
  EXPECT_EQ(fallbacks, 3);
}

// Closed domain: everything injected is stored (compressed) or fills the fracture.
TEST(FlowSolver, ClosedDomainStoresInjection) {
  FlowParams fp;
  FlowLattice L(small_packing(), fp);
  FlowSolver s(L);
  s.set_injection(L.locate(7.5, 7.5), 1e-6);
  for (int n = 0; n < 20; ++n) {
    if (n == 10) L.set_aperture(L.throats() / 2, 1e-4);  // a fracture opens: volume sink
    const StepStats st = s.step(100.0);
    EXPECT_LT(st.balance.relative_error(), fracpipe::tol::kMassBalance);
    EXPECT_EQ(st.balance.leaked, 0.0);
  }
  const MassBalance& m = s.cumulative();
  EXPECT_NEAR(m.injected, 20 * 100 * 1e-6, 1e-15);
  EXPECT_NEAR(m.fracture, L.total_fracture_volume(), 1e-15);
  EXPECT_LT(m.relative_error(), fracpipe::tol::kMassBalance);
  EXPECT_GT(m.stored, 0.0);
  EXPECT_TRUE(std::isfinite(s.pressure()[0]));
}

// Changing the set of fixed pores redoes the analysis; a steady solve without any fixed
// pore has no solution and says so.
TEST(FlowSolver, FixedSetChangesAndSingularSteady) {
  FlowLattice L(small_packing());
  FlowSolver s(L);
  EXPECT_THROW(s.steady(), common::RunError);
  s.fix_pressure(0, 1e5);
  s.fix_pressure(L.pores() - 1, 0.0);
  const StepStats st = s.steady();
  EXPECT_LT(st.balance.relative_error(), fracpipe::tol::kMassBalance);
  EXPECT_NEAR(s.fixed_inflow(0), -s.fixed_inflow(L.pores() - 1),
              1e-12 * std::abs(s.fixed_inflow(0)));
  s.release_pressure(L.pores() - 1);
  s.fix_pressure(L.pores() / 2, 0.0);
  EXPECT_LT(s.steady().balance.relative_error(), fracpipe::tol::kMassBalance);
  for (double v : s.pressure()) {
    EXPECT_GE(v, -1e-6);
    EXPECT_LE(v, 1e5 + 1e-6);  // maximum principle (positive transmissibilities)
  }
}

// The fixed-stress term of the coupling (FlowSolver::set_stabilization): extra storage
// c_k (p_k - p_ref_k) on the crack pores. It leaves a solution with p = p_ref unchanged (the
// coupling's fixed point), it is counted in the stabilised step's balance, and a step after
// clear_stabilization() is the plain one again.
TEST(FlowSolver, FixedStressTermKeepsTheFixedPoint) {
  CrackPair c(FlowSolverOptions{}, FlowSolverOptions{});
  FlowLattice& L = c.L;
  FlowSolver &a = c.a, &b = c.b;
  for (int t : c.crack) L.set_aperture(t, 1e-4);
  for (FlowSolver* sv : {&a, &b}) sv->set_pressure(sv->pressure());  // the open crack as reference
  std::vector<double> comp(L.pores(), 0.0);
  for (int t : c.crack) comp[L.throat(t).a] = comp[L.throat(t).b] = 1e-12;  // m^3/Pa
  // Step 1: b plain; a with the term about b's answer gives b's answer.
  b.step(10.0);
  a.set_stabilization(comp, b.pressure());
  const StepStats s1 = a.step(10.0);
  EXPECT_LE(relative_pressure_difference(a, b), fracpipe::tol::kFactorAgreement);
  EXPECT_LT(s1.balance.relative_error(), fracpipe::tol::kMassBalance);
  EXPECT_GT(s1.rank1_updates + static_cast<int>(s1.refactored), 0);  // the factor follows c
  // Step 2: about the step's start pressure the term holds the pressure back (the crack
  // opens under its rise), and the stabilised balance still closes.
  const int src = L.throat(c.crack[c.crack.size() / 2]).a;
  const double before = a.pressure()[src];
  a.set_stabilization(comp, a.pressure());
  const StepStats s2 = a.step(10.0), p2 = b.step(10.0);
  EXPECT_GT(b.pressure()[src], before);  // the injection raises it
  EXPECT_GT(a.pressure()[src], before);
  EXPECT_LT(a.pressure()[src], b.pressure()[src]);
  EXPECT_LT(s2.balance.relative_error(), fracpipe::tol::kMassBalance);
  EXPECT_LT(p2.balance.relative_error(), fracpipe::tol::kMassBalance);
  // Cleared: a redoes b's step 2 from b's step-1 state exactly.
  a.clear_stabilization();
  std::vector<double> p1b = b.pressure();
  EXPECT_THROW(a.set_stabilization(std::vector<double>(3, 0.0), p1b), std::invalid_argument);
  std::vector<double> neg(L.pores(), 0.0);
  neg[0] = -1;
  EXPECT_THROW(a.set_stabilization(neg, p1b), std::invalid_argument);
  EXPECT_FALSE(a.stabilized());
  a.set_pressure(p1b);
  b.set_pressure(p1b);
  const StepStats s3 = a.step(10.0);
  b.step(10.0);
  EXPECT_LE(relative_pressure_difference(a, b), fracpipe::tol::kFactorAgreement);
  EXPECT_LT(s3.balance.relative_error(), fracpipe::tol::kMassBalance);
}

// FlowParams::cavitation against its exact answers. A crack opens in rock with no matrix
// flow (permeability 0), so its pores form a closed region: the liquid in them expands to
// the cavitation pressure p_c and the rest of the new volume stays unfilled, cavity = dV +
// S p_c (p_c < 0). Injection at one end then refills the pores from there: a front behind
// which the pores are full and above p_c, ahead of which they stay at p_c with a cavity
// (each pore at one of its bounds), while the fluid content sum S (p - p_c) - cavity grows
// by exactly what was injected. Once it all settles the pressure is p_c plus the injected
// volume beyond the cavity over the storage. Without cavitation the same opening pulls the
// liquid below p_c. Tolerances: 1e-6 relative, the cavity's compliance (1e6 times the
// pore's storage and conductances) holding p_c to about 1e-6 of the pressure change.
TEST(FlowSolver, CavitationLeavesTheVolumeTheLiquidCannotFill) {
  constexpr double pc = -1e6;
  auto lattice = [](bool cavitation) {
    FlowParams fp;
    fp.permeability = 0;
    fp.cavitation = cavitation;
    fp.cavitation_pressure = pc;
    return FlowLattice(small_packing(), fp);
  };
  FlowLattice L = lattice(true), plain = lattice(false);
  const std::vector<int> crack = L.throats_crossing(1, 7.3, 14, 7.3);
  ASSERT_GT(crack.size(), 10u);
  FlowSolver s(L), ref(plain);
  for (int t : crack) {
    L.set_aperture(t, 1e-4);
    plain.set_aperture(t, 1e-4);
  }
  std::set<int> crack_pores;
  for (int t : crack) crack_pores.insert({L.throat(t).a, L.throat(t).b});
  double dv = 0, storage = 0;
  for (int k : crack_pores) {
    dv += L.fracture_volume(k);
    storage += L.storage(k);
  }
  auto content = [&] {  // fluid in the crack's pores beyond "full at p_c" (m^3)
    double f = -s.total_cavity();
    for (int k : crack_pores) f += L.storage(k) * (s.pressure()[k] - pc);
    return f;
  };
  const double dt = 10;
  // Opening: the liquid expands to p_c, the cavity takes the rest.
  const StepStats s1 = s.step(dt);
  ref.step(dt);
  const double cavity = dv + storage * pc;
  ASSERT_GT(cavity, 0.2 * dv);  // the opening is far beyond what expansion can fill
  EXPECT_NEAR(s.total_cavity(), cavity, 1e-6 * cavity);
  EXPECT_NEAR(s1.balance.cavity, cavity, 1e-6 * cavity);
  EXPECT_LT(s1.balance.relative_error(), fracpipe::tol::kMassBalance);
  EXPECT_EQ(s1.cavitated_pores, static_cast<int>(crack_pores.size()));
  EXPECT_TRUE(s1.cavitation_settled);
  for (int k = 0; k < L.pores(); ++k) {
    if (crack_pores.count(k)) {
      EXPECT_NEAR(s.pressure()[k], pc, 1e-6 * std::abs(pc));
      EXPECT_LT(ref.pressure()[k], 1.5 * pc);  // the plain liquid is pulled well below p_c
    } else {
      EXPECT_EQ(s.pressure()[k], 0.0);
      EXPECT_EQ(s.cavity()[k], 0.0);
    }
  }
  // Half the cavity injected at the crack's first pore: a refilled stretch behind a front.
  // The step is taken, rolled back to its start (pressures and cavities, as a coupled step
  // redoes its flow solve) and taken again: the same answer.
  const int src = L.throat(crack.front()).a;
  s.set_injection(src, 0.5 * cavity / dt);
  const std::vector<double> p_start = s.pressure(), cavity_start = s.cavity();
  s.step(dt);
  const std::vector<double> p_first = s.pressure(), cavity_first = s.cavity();
  s.set_pressure(p_start, cavity_start);
  EXPECT_NEAR(s.total_cavity(), cavity, 1e-6 * cavity);
  const StepStats s2 = s.step(dt);
  for (int k = 0; k < L.pores(); ++k) {
    EXPECT_NEAR(s.pressure()[k], p_first[k], 1e-9 * std::abs(pc));
    EXPECT_NEAR(s.cavity()[k], cavity_first[k], 1e-9 * cavity);
  }
  EXPECT_TRUE(s2.cavitation_settled);
  EXPECT_LT(s2.balance.relative_error(), fracpipe::tol::kMassBalance);
  EXPECT_NEAR(content(), -0.5 * cavity, 1e-6 * cavity);
  int full = 0, cavitated = 0;
  for (int k : crack_pores) {
    const double cav = s.cavity()[k], p = s.pressure()[k];
    EXPECT_GE(cav, -1e-12 * cavity);
    EXPECT_GE(p, pc - 1e-6 * std::abs(pc));
    EXPECT_TRUE(cav <= 1e-9 * cavity || std::abs(p - pc) <= 1e-6 * std::abs(pc)) << k;
    full += cav == 0 && p > pc + 1;
    cavitated += cav > 0;
  }
  EXPECT_EQ(s.cavity()[src], 0.0);
  EXPECT_GT(s.pressure()[src], pc + 1e3);
  EXPECT_GT(full, 1);
  EXPECT_GT(cavitated, 1);
  EXPECT_EQ(cavitated, s2.cavitated_pores);
  // The rest plus 1e-4 m^3, then long steps without injection until it settles.
  const double excess = 1e-4;
  s.set_injection(src, (0.5 * cavity + excess) / dt);
  EXPECT_LT(s.step(dt).balance.relative_error(), fracpipe::tol::kMassBalance);
  s.set_injection(src, 0.0);
  for (int n = 0; n < 5; ++n)
    EXPECT_LT(s.step(1e6).balance.relative_error(), fracpipe::tol::kMassBalance);
  EXPECT_EQ(s.total_cavity(), 0.0);
  EXPECT_NEAR(content(), excess, 1e-6 * cavity);
  const double rise = excess / storage;
  for (int k : crack_pores) EXPECT_NEAR(s.pressure()[k] - pc, rise, 1e-6 * rise) << k;
  EXPECT_LT(s.cumulative().relative_error(), fracpipe::tol::kMassBalance);
}
