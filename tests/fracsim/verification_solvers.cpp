// Direct (CHOLMOD) and relaxation (the seed's damped scheme) solvers reach the same
// equilibrium on the same state (issue 2).
#include <gtest/gtest.h>

#include <chrono>

#include "fracsim/calibration.hpp"
#include "fracsim/crack.hpp"
#include "support/tolerances.hpp"

using namespace fracsim;

TEST(Solvers, DirectAndRelaxationAgreeOnPressurisedCrack) {
  PackingParams pp;
  pp.box = Box{0, 0, 30, 30};
  pp.r_min = 0.4;
  pp.r_max = 0.6;
  pp.seed = 5;
  const Packing p = generate_packing(pp);
  MechParams mp;
  mp.beam_E = 3e10;
  Model m(p, mp);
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
