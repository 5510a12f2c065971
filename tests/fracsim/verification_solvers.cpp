// Direct (CHOLMOD) and relaxation (the seed's damped scheme) solvers reach the same
// equilibrium on the same state (issue 2).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <random>

#include "fracsim/calibration.hpp"
#include "fracsim/crack.hpp"
#include "support/tolerances.hpp"

using namespace fracsim;

namespace {
// A 30 m x 30 m block of discs 0.4-0.6 m and its model (beam modulus 30 GPa).
Packing block(std::uint64_t seed) {
  PackingParams pp;
  pp.box = Box{0, 0, 30, 30};
  pp.r_min = 0.4;
  pp.r_max = 0.6;
  pp.seed = seed;
  return generate_packing(pp);
}
Model block_model(const Packing& p) {
  MechParams mp;
  mp.beam_E = 3e10;
  return Model(p, mp);
}
}  // namespace

TEST(Solvers, DirectAndRelaxationAgreeOnPressurisedCrack) {
  const Packing p = block(5);
  Model m = block_model(p);
  Crack c;
  c.cx = 15;
  c.cy = 15;
  c.half_length = 4;
  c.angle = 0.3;
  c.pressure = 1e6;
  const auto cuts = cut_bonds(p, c);
  open_crack(m, cuts);
  add_crack_pressure(m, c, cuts, c.pressure);
  m.walls.displacement = {1e-4, 1e-4, 2e-4, 2e-4};

  Eigen::VectorXd ud, ur;
  const auto t0 = std::chrono::steady_clock::now();
  const SolveStats sd = make_direct_solver()->solve(m, ud);
  const auto t1 = std::chrono::steady_clock::now();
  RelaxationOptions ro;
  ro.tolerance = 1e-11;  // the residual the direct solve is compared at (see below)
  const SolveStats sr = make_relaxation_solver(ro)->solve(m, ur);
  const auto t2 = std::chrono::steady_clock::now();
  ASSERT_TRUE(sr.converged);
  const double diff = (ud - ur).norm() / ud.norm();
  std::printf(
      "direct: residual %.2e in %.3f s; relaxation: %ld sweeps to %.2e in %.3f s; "
      "relative difference %.2e\n",
      sd.residual, std::chrono::duration<double>(t1 - t0).count(), sr.iterations, sr.residual,
      std::chrono::duration<double>(t2 - t1).count(), diff);
  EXPECT_LT(sd.residual, 1e-11);
  EXPECT_LT(diff, fracpipe::tol::kSolverAgreement);
}

// A rubble zone: every bond inside a disc of radius 5 broken, so dozens of loose particles
// are held only by unilateral contacts, pushed by the compressed walls and by random loads
// (the fluid forces of a fracture). Full active-set steps of penalty contacts cycle on
// such a state; the line-searched passes must settle it to round-off, with no help from
// the relaxation solver, at the relaxation solver's equilibrium.
TEST(Solvers, DirectSettlesRubbleHeldOnlyByContacts) {
  const Packing p = block(9);
  Model m = block_model(p);
  m.contacts_enabled = true;
  std::vector<char> loose(p.size(), 1);
  for (int b = 0; b < m.bonds(); ++b) {
    const Bond& bd = p.bonds[b];
    const double mx = 0.5 * (p.x[bd.i] + p.x[bd.j]) - 15, my = 0.5 * (p.y[bd.i] + p.y[bd.j]) - 15;
    if (std::hypot(mx, my) < 5)
      m.state[b] = BondState::kBroken;
    else
      loose[bd.i] = loose[bd.j] = 0;
  }
  int n_loose = 0;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> f(-2e4, 2e4);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::hypot(p.x[i] - 15, p.y[i] - 15) < 5) {
      n_loose += loose[i];
      m.f_ext[3 * i] += f(rng);
      m.f_ext[3 * i + 1] += f(rng);
    }
  m.walls.displacement = {2e-4, 2e-4, 3e-4, 3e-4};
  ASSERT_GT(n_loose, 20);

  Eigen::VectorXd ud, ur;
  const SolveStats sd = make_direct_solver()->solve(m, ud);
  RelaxationOptions ro;
  ro.tolerance = 1e-11;
  ro.max_sweeps = 4000000;
  const SolveStats sr = make_relaxation_solver(ro)->solve(m, ur);
  ASSERT_TRUE(sr.converged);
  const double diff = (ud - ur).norm() / ud.norm();
  std::printf(
      "%d loose particles; direct: %ld passes (%ld line-searched), residual %.2e; "
      "relaxation: %ld sweeps; relative difference %.2e\n",
      n_loose, sd.iterations, sd.line_searches, sd.residual, sr.iterations, diff);
  EXPECT_TRUE(sd.converged);
  EXPECT_GT(sd.line_searches, 0);  // the state is hard enough to need the line search
  EXPECT_LT(sd.residual, 1e-10);   // the settled limit of the line-searched passes
  EXPECT_LT(diff, fracpipe::tol::kSolverAgreement);
}
