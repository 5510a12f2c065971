// Beam and contact kernels against hand computations; the rank-3 downdate of a broken bond
// against a fresh factorisation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "fracsim/beam.hpp"
#include "fracsim/mechanics.hpp"
#include "fracsim/packing.hpp"
#include "support/tolerances.hpp"

using namespace fracsim;
using fracpipe::tol::kRoundOff;

namespace {
// E = 1e9 Pa, w = 0.2 m, L = 0.2 m, G = E / 2 -> A = 0.2, I = w^3/12 = 6.6667e-4,
// Phi = 12 E I / (G A L^2) = 2 w^2 / L^2 = 2, kn = E A / L = 1e9,
// c = E I / (L (1 + Phi)) = 1e9 * 6.6667e-4 / 0.6 = 1.11111e6.
BeamSection hand_section() {
  BeamSection s;
  s.length = 0.2;
  s.width = 0.2;
  s.E = 1e9;
  s.G = 0.5e9;
  return s;
}
}  // namespace

TEST(BeamKernel, SectionConstantsMatchHandValues) {
  const BeamSection s = hand_section();
  EXPECT_NEAR(s.axial_stiffness(), 1e9, 1e9 * kRoundOff);
  EXPECT_NEAR(s.phi(), 2.0, kRoundOff);
  EXPECT_NEAR(s.bending_coefficient(), 1e9 * (0.008 / 12.0) / 0.6, 1e6 * kRoundOff);
}

TEST(BeamKernel, PureStretchGivesAxialForceOnly) {
  const BeamSection s = hand_section();
  // Bond along +x; j moves 1e-5 m along x: tension N = kn * 1e-5 = 1e4 N.
  const BeamForces f = beam_forces(1, 0, s, {0, 0, 0, 1e-5, 0, 0});
  EXPECT_NEAR(f.axial, 1e4, 1e4 * kRoundOff);
  EXPECT_NEAR(f.shear, 0, kRoundOff);
  // Internal force vector: -N on i's x dof, +N on j's x dof.
  EXPECT_NEAR(f.dof[0], -1e4, 1e4 * kRoundOff);
  EXPECT_NEAR(f.dof[3], 1e4, 1e4 * kRoundOff);
  EXPECT_NEAR(f.energy, 0.5 * 1e4 * 1e-5, 1e-1 * kRoundOff);
}

TEST(BeamKernel, EndRotationGivesTimoshenkoMoments) {
  const BeamSection s = hand_section();
  const double c = s.bending_coefficient(), th = 1e-4;
  const BeamForces f = beam_forces(1, 0, s, {0, 0, th, 0, 0, 0});
  // M_i = c (4 + Phi) theta = 6 c theta, M_j = c (2 - Phi) theta = 0 for Phi = 2.
  EXPECT_NEAR(f.moment_i, 6 * c * th, 6 * c * th * kRoundOff);
  EXPECT_NEAR(f.moment_j, 0.0, c * th * kRoundOff);
  EXPECT_NEAR(f.shear, 6 * c * th / 0.2, 6 * c * th / 0.2 * kRoundOff);
  EXPECT_NEAR(f.axial, 0.0, kRoundOff);
}

TEST(BeamKernel, RigidBodyMotionsAreForceFree) {
  const BeamSection s = hand_section();
  const double nx = std::cos(0.3), ny = std::sin(0.3), L = s.length;
  // Translation.
  for (double v : beam_forces(nx, ny, s, {1e-3, -2e-3, 0, 1e-3, -2e-3, 0}).dof)
    EXPECT_NEAR(v, 0.0, 1e-3);
  // Small rigid rotation omega about particle i: u_j = omega x (L n), both theta = omega.
  const double w = 1e-6;
  const Dofs6 u{0, 0, w, -w * L * ny, w * L * nx, w};
  for (double v : beam_forces(nx, ny, s, u).dof) EXPECT_NEAR(v, 0.0, 1e-9);
}

TEST(BeamKernel, StiffnessIsSymmetricRankThreeAndMatchesForces) {
  const BeamSection s = hand_section();
  const double nx = std::cos(1.1), ny = std::sin(1.1);
  const auto k = beam_stiffness(nx, ny, s);
  Eigen::Matrix<double, 6, 6> K;
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) K(r, c) = k[r * 6 + c];
  EXPECT_LT((K - K.transpose()).norm(), kRoundOff * K.norm());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> es(K);
  int nonzero = 0;
  for (int i = 0; i < 6; ++i) {
    EXPECT_GT(es.eigenvalues()[i], -1e-9 * K.norm());
    nonzero += es.eigenvalues()[i] > 1e-9 * K.norm();
  }
  EXPECT_EQ(nonzero, 3);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(-1e-4, 1e-4);
  Dofs6 u;
  for (double& v : u) v = U(rng);
  const BeamForces f = beam_forces(nx, ny, s, u);
  Eigen::Matrix<double, 6, 1> uv;
  for (int i = 0; i < 6; ++i) uv[i] = u[i];
  const Eigen::Matrix<double, 6, 1> Ku = K * uv;
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(f.dof[i], Ku[i], kRoundOff * Ku.norm() * 10);
  EXPECT_NEAR(f.energy, 0.5 * uv.dot(Ku), 1e-9 * std::abs(uv.dot(Ku)));
}

TEST(FailureIndex, TensionOnlyStrainTermAndRotationTerm) {
  BeamDeformation d;
  d.elongation = 2e-3 * 0.2;  // strain 2e-3 on L0 = 0.2
  d.phi_i = 1e-3;
  d.phi_j = -3e-3;
  FailureIndex f = failure_index(d, 0.2, 1e-3, 1e-2);
  EXPECT_NEAR(f.strain_term, 4.0, kRoundOff);    // (2e-3 / 1e-3)^2
  EXPECT_NEAR(f.rotation_term, 0.3, kRoundOff);  // max(|phi|) / phi_c = 3e-3 / 1e-2
  EXPECT_NEAR(f.tau, 4.3, kRoundOff);
  EXPECT_TRUE(f.tensile());
  d.elongation = -5e-3 * 0.2;  // compression does not count (DESIGN 3.3)
  f = failure_index(d, 0.2, 1e-3, 1e-2);
  EXPECT_EQ(f.strain_term, 0.0);
  EXPECT_NEAR(f.tau, 0.3, kRoundOff);
  EXPECT_FALSE(f.tensile());
}

TEST(ContactKernel, PushesOnlyWhenCloserThanRestLength) {
  // Pair along +y, stiffness 2e8; j moves toward i by 1e-6: force 200 N pushing apart.
  const Dofs6 f = contact_forces(0, 1, 2e8, {0, 0, 0, 0, -1e-6, 0});
  EXPECT_NEAR(f[1], 200.0, 200 * kRoundOff);  // K u on i: +200 (beam pushes i down: -f)
  EXPECT_NEAR(f[4], -200.0, 200 * kRoundOff);
  EXPECT_EQ(f[2], 0.0);
  const Dofs6 g = contact_forces(0, 1, 2e8, {0, 0, 0, 0, 1e-6, 0});
  for (double v : g) EXPECT_EQ(v, 0.0);
}

namespace {
Packing small_packing(std::uint64_t seed) {
  PackingParams pp;
  pp.box = Box{0, 0, 12, 12};
  pp.r_min = 0.4;
  pp.r_max = 0.6;
  pp.seed = seed;
  return generate_packing(pp);
}
}  // namespace

TEST(DirectSolver, DowndateMatchesFreshFactorisation) {
  const Packing p = small_packing(11);
  MechParams mp;
  mp.beam_E = 1e10;
  Model m(p, mp);
  m.walls.displacement = {1e-3, 1e-3, 2e-3, 2e-3};
  // A sideways load on one particle to make the state non-symmetric.
  m.f_ext[3 * (p.size() / 2)] = 1e5;
  auto upd = make_direct_solver();
  Eigen::VectorXd u;
  upd->solve(m, u);
  // Break 20 bonds spread over the sample, one at a time: updown path vs a fresh solver.
  for (int k = 0; k < 20; ++k) {
    const int b = (k * 7919) % m.bonds();
    if (m.state[b] != BondState::kIntact) continue;
    m.state[b] = BondState::kBroken;
    m.contacts_enabled = true;
    const SolveStats st = upd->solve(m, u);
    EXPECT_FALSE(st.refactored);
    EXPECT_GT(st.updates, 0);
    auto fresh = make_direct_solver();
    Eigen::VectorXd v = u;
    fresh->solve(m, v);
    EXPECT_LT((u - v).norm(), fracpipe::tol::kFactorAgreement * v.norm()) << "after break " << k;
    EXPECT_LT(st.residual, 1e-10);
  }
}

TEST(DirectSolver, FloatingParticleDoesNotMakeKSingular) {
  const Packing p = small_packing(12);
  Model m(p, MechParams{});
  m.walls.displacement = {1e-4, 1e-4, 1e-4, 1e-4};
  // Cut every bond of particle 0: it floats, held only by the weak anchor.
  for (int b = 0; b < m.bonds(); ++b)
    if (p.bonds[b].i == 0 || p.bonds[b].j == 0) m.state[b] = BondState::kBroken;
  m.contacts_enabled = true;
  Eigen::VectorXd u;
  const SolveStats st = make_direct_solver()->solve(m, u);
  EXPECT_TRUE(st.converged);
  EXPECT_TRUE(u.allFinite());
}

// Batches of breaks (mechanics.bonds_per_solve, batch_separation): one bond per solve by
// default; with more, the bonds of one batch are the worst over the limit that lie the
// separation apart (midpoints, in mean bond lengths), so one tip still breaks bond by bond.
TEST(Breaking, BatchesHoldTheirSeparation) {
  Packing p = small_packing(13);
  for (Bond& b : p.bonds) b.eps_c = b.phi_c = 1e-7;  // nearly every bond over the limit
  auto run = [&](int per_solve, double separation, std::vector<std::vector<int>>& batches) {
    Model m(p, MechParams{});
    m.walls.displacement = {1e-3, 1e-3, 2e-3, 2e-3};
    auto solver = make_direct_solver();
    Eigen::VectorXd u;
    std::vector<Event> events;
    BreakOptions o;
    o.bonds_per_solve = per_solve;
    o.batch_separation = separation;
    o.max_breaks = 40;
    std::size_t seen = 0;
    batches.clear();
    o.after_breaks = [&] {
      batches.emplace_back();
      for (; seen < events.size(); ++seen) batches.back().push_back(events[seen].bond);
    };
    return equilibrate_and_break(m, *solver, u, 0.0, o, events);
  };
  auto midpoint_distance = [&](int a, int b) {
    const Bond &ba = p.bonds[a], &bb = p.bonds[b];
    return std::hypot(0.5 * (p.x[ba.i] + p.x[ba.j] - p.x[bb.i] - p.x[bb.j]),
                      0.5 * (p.y[ba.i] + p.y[ba.j] - p.y[bb.i] - p.y[bb.j]));
  };
  std::vector<std::vector<int>> batches;
  const BreakStats one = run(1, 4.0, batches);
  EXPECT_TRUE(one.hit_limit);
  EXPECT_EQ(one.breaks, 40);
  for (const auto& bt : batches) EXPECT_EQ(bt.size(), 1u);

  const BreakStats sep = run(8, 4.0, batches);
  EXPECT_GE(sep.breaks, 40);
  EXPECT_LT(sep.solves, sep.breaks / 2) << "batches of several separated bonds";
  std::size_t largest = 0;
  for (const auto& bt : batches) {
    largest = std::max(largest, bt.size());
    EXPECT_LE(bt.size(), 8u);
    for (std::size_t a = 0; a < bt.size(); ++a)
      for (std::size_t b = a + 1; b < bt.size(); ++b)
        EXPECT_GE(midpoint_distance(bt[a], bt[b]),
                  4.0 * 0.5 * (p.bonds[bt[a]].length0 + p.bonds[bt[b]].length0))
            << "bonds " << bt[a] << " and " << bt[b];
  }
  EXPECT_GT(largest, 1u);

  const BreakStats top = run(8, 0.0, batches);  // no separation: the 8 worst, wherever
  EXPECT_EQ(batches.front().size(), 8u);
  EXPECT_LE(top.solves, sep.solves);
}

// BreakOptions::should_stop (a signal to stop the run) ends the breaking before the next
// batch: the breaks so far are reported and kept, no more follow.
TEST(Breaking, StopsBeforeTheNextBatchWhenAsked) {
  Packing p = small_packing(13);
  for (Bond& b : p.bonds) b.eps_c = b.phi_c = 1e-7;  // nearly every bond over the limit
  Model m(p, MechParams{});
  m.walls.displacement = {1e-3, 1e-3, 2e-3, 2e-3};
  auto solver = make_direct_solver();
  Eigen::VectorXd u;
  std::vector<Event> events;
  BreakOptions o;
  o.max_breaks = 40;
  int asked = 0;
  o.should_stop = [&] { return ++asked > 5; };
  const BreakStats st = equilibrate_and_break(m, *solver, u, 0.0, o, events);
  EXPECT_TRUE(st.stopped);
  EXPECT_FALSE(st.hit_limit);
  EXPECT_EQ(st.breaks, 5);
  EXPECT_EQ(events.size(), 5u);
  EXPECT_EQ(asked, 6);
  long broken = 0;
  for (BondState s : m.state) broken += s == BondState::kBroken;
  EXPECT_EQ(broken, 5);
}
