// Built-in forward model against exact solutions (DESIGN 7, issue 4): transient 1D linear
// flow (erfc), radial drawdown of a rate well (line source, E1), mass balance to round-off
// across a 1e8 permeability contrast, exact restart; timings for 20x20 .. 200x200 grids.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "flow/builtin.hpp"
#include "support/tolerances.hpp"

using namespace flow;
namespace tol = fracpipe::tol;

namespace {

// E1(x) = -Ei(-x) (C++17 special math: std::expint is Ei).
double e1(double x) {
  return -std::expint(-x);
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

constexpr double kPerm = 1e-13;  // 100 mD
constexpr double kMu = 1e-3;
constexpr double kPhi = 0.2;
constexpr double kCt = 1e-9;
constexpr double kEta = kPerm / (kMu * kPhi * kCt);  // 0.5 m^2/s

// ---- (a) 1D linear flow ---------------------------------------------------------------
// A row of cells, initially at 0, the face x = 0 held at p0 from t = 0: a BHP well in the
// first cell whose index is the half-cell transmissibility 2 k A / (dx mu) puts p0 exactly on
// that face, so cell i sits at x = (i + 1/2) dx. Far end closed, 1 km away: at t_end,
// x / (2 sqrt(eta t)) = 7 there and erfc is 1e-23.
struct LinearResult {
  double max_error = 0;  // max over cells of |p - p_exact| / p0 at t_end
  double l2_error = 0;   // sqrt(mean over cells within 4 sqrt(eta t) of (p - p_exact)^2) / p0
  double worst_mass_balance = 0;
};

LinearResult linear_flow(double dx, int steps) {
  const double length = 1000, t_end = 1e4, p0 = 1e6;
  const int nx = static_cast<int>(std::lround(length / dx));
  const Grid g = Grid::uniform(nx, 1, 1, dx, 10, 10, kPerm, kPhi);
  Well w;
  w.name = "BOUNDARY";
  w.completions = {{0, 0, 0, 2 * kPerm * g.dy * g.dz / (dx * kMu)}};
  w.control = WellControl::kBhp;
  w.target = p0;
  BuiltinModel model(g, Fluid{kMu, kCt, 0}, {w});
  LinearResult r;
  for (int s = 0; s < steps; ++s)
    r.worst_mass_balance =
        std::max(r.worst_mass_balance, model.step(t_end / steps).mass_balance_error);
  const auto& p = model.state().pressure;
  double sum2 = 0;
  int counted = 0;
  for (int i = 0; i < nx; ++i) {
    const double x = (i + 0.5) * dx;
    const double exact = p0 * std::erfc(x / (2 * std::sqrt(kEta * t_end)));
    const double err = std::abs(p[i] - exact) / p0;
    r.max_error = std::max(r.max_error, err);
    if (x < 4 * std::sqrt(kEta * t_end)) {
      sum2 += err * err;
      ++counted;
    }
  }
  r.l2_error = std::sqrt(sum2 / counted);
  return r;
}

}  // namespace

TEST(BuiltinVerification, LinearFlowMatchesErfc) {
  // dx halves and dt quarters per level: backward Euler is O(dt), two-point flux O(dx^2),
  // so with dt ~ dx^2 the error should fall ~4x per level (second order in dx).
  const double dxs[] = {20, 10, 5, 2.5};
  const int steps[] = {10, 40, 160, 640};
  std::vector<double> errs;
  std::printf("1D linear flow vs erfc at t = 1e4 s (eta = %.2g m^2/s)\n", kEta);
  std::printf("  %8s %6s %14s %14s %14s\n", "dx (m)", "steps", "max|e|/p0", "L2 e/p0",
              "mass balance");
  for (int l = 0; l < 4; ++l) {
    const LinearResult r = linear_flow(dxs[l], steps[l]);
    std::printf("  %8.3g %6d %14.4e %14.4e %14.2e", dxs[l], steps[l], r.max_error, r.l2_error,
                r.worst_mass_balance);
    if (l > 0) std::printf("   order %.2f", std::log2(errs.back() / r.max_error));
    std::printf("\n");
    errs.push_back(r.max_error);
    EXPECT_LE(r.worst_mass_balance, tol::kBuiltinMassBalance);
  }
  EXPECT_LE(errs.back(), tol::kBuiltinAnalytic);
  for (std::size_t l = 1; l < errs.size(); ++l) EXPECT_LT(errs[l], 0.5 * errs[l - 1]);
  // Observed order over the last two levels: 2 expected, accept >= 1.5.
  EXPECT_GE(std::log2(errs[2] / errs[3]), 1.5);
}

TEST(BuiltinVerification, RadialDrawdownMatchesLineSource) {
  // 201 x 201 x 1 cells of 10 m, well in the centre cell producing q at constant rate.
  // p_i - p = q mu / (4 pi k h) E1(r^2 / (4 eta t)).
  // Backward Euler's error on this log-like response is ~ dt / (4 t) relative, so the step
  // doubles whenever it falls below 1% of the elapsed time (8 distinct steps, 8 factorisations).
  const int n = 201;
  const double dx = 10, h = 10, q = -1e-3, p_i = 3e7, t_end = 1.2e5;
  const Grid g = Grid::uniform(n, n, 1, dx, dx, h, kPerm, kPhi);
  Well w;
  w.name = "PROD";
  w.completions = {{n / 2, n / 2, 0, 0.0}};
  w.radius = 0.1;
  w.control = WellControl::kRate;
  w.target = q;
  BuiltinModel model(g, Fluid{kMu, kCt, p_i}, {w});
  const double scale = -q * kMu / (4 * M_PI * kPerm * h);
  // Observation cells (offset in cells along x, and along the diagonal).
  struct Obs {
    int di, dj;
    double worst = 0;
  };
  Obs obs[] = {{5, 0}, {10, 0}, {20, 0}, {30, 0}, {7, 7}, {14, 14}, {21, 21}};
  const double boundary = (n / 2 + 0.5) * dx;  // distance from the well to the nearest wall
  double worst = 0, worst_mb = 0, worst_well = 0;
  int compared = 0, steps = 0;
  double dt = 10;
  while (model.state().time < t_end) {
    if (dt < 0.01 * model.state().time) dt *= 2;
    const StepReport rep = model.step(dt);
    ++steps;
    worst_mb = std::max(worst_mb, rep.mass_balance_error);
    const double t = rep.time;
    for (Obs& o : obs) {
      const double r = dx * std::hypot(o.di, o.dj);
      const double u = r * r / (4 * kEta * t);
      // Compare once the point is well inside the log-approximation regime (u <= 0.5) ...
      if (u > 0.5) continue;
      const double exact = scale * e1(u);
      // ... and while the nearest image well (the closed boundary) changes it by < 0.1%.
      const double image = scale * e1(std::pow(2 * boundary - r, 2) / (4 * kEta * t));
      ASSERT_LT(image, 1e-3 * exact) << "boundary felt at r = " << r << ", t = " << t;
      const double num = p_i - model.state().pressure[g.index(n / 2 + o.di, n / 2 + o.dj, 0)];
      o.worst = std::max(o.worst, std::abs(num - exact) / exact);
      worst = std::max(worst, o.worst);
      ++compared;
    }
    // Peaceman: at late times the flowing pressure follows the line source at r_w.
    if (t >= 1e4) {
      const double exact = scale * e1(w.radius * w.radius / (4 * kEta * t));
      worst_well = std::max(worst_well, std::abs(p_i - rep.wells[0].bhp - exact) / exact);
    }
  }
  std::printf(
      "radial drawdown vs line source, %d x %d cells of %g m, %d steps (dt 10 s .. %g s) "
      "to t = %g s:\n  max relative error of the drawdown over %d (cell, time) pairs with "
      "r^2/(4 eta t) <= 0.5: %.4e\n",
      n, n, dx, steps, dt, model.state().time, compared, worst);
  for (const Obs& o : obs)
    std::printf("    r = %6.1f m: %.4e\n", dx * std::hypot(o.di, o.dj), o.worst);
  std::printf(
      "  well flowing pressure (Peaceman) vs line source at r_w, t >= 1e4 s: %.4e\n"
      "  worst step mass balance %.2e, factorisations %d\n",
      worst_well, worst_mb, model.stats().factorizations);
  EXPECT_GT(compared, 200);
  EXPECT_LE(worst, tol::kBuiltinAnalytic);
  EXPECT_LE(worst_well, tol::kBuiltinAnalytic);
  EXPECT_LE(worst_mb, tol::kBuiltinMassBalance);
}

namespace {

// 3D grid with nanodarcy matrix (1e-20 m^2) and an open "fracture" plane and line at
// 1e-12 m^2 (1e8 contrast), a rate injector in the fracture, a BHP producer at the far end
// of the fracture and a rate producer in the matrix.
struct Contrast {
  Grid grid;
  std::vector<Well> wells;
};

Contrast contrast_case(int nx, int ny, int nz) {
  Contrast c;
  c.grid = Grid::uniform(nx, ny, nz, 5, 5, 4, 1e-20, 0.05);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const int id = c.grid.index(i, j, k);
        const bool frac = j == ny / 2 || (i == nx / 3 && k == nz / 2);
        if (frac) {
          c.grid.kx[id] = c.grid.ky[id] = c.grid.kz[id] = 1e-12;
          c.grid.porosity[id] = 0.5;
          c.grid.fracture[id] = 1;
        } else {
          // Mild layering in the matrix.
          c.grid.kx[id] = c.grid.ky[id] = 1e-20 * (1 + k);
          c.grid.kz[id] = 1e-21;
        }
      }
  Well inj;
  inj.name = "INJ";
  for (int k = 0; k < nz; ++k) inj.completions.push_back({1, ny / 2, k, 0.0});
  inj.control = WellControl::kRate;
  inj.target = 2e-5;
  Well prod;
  prod.name = "PROD";
  for (int k = 0; k < nz; ++k) prod.completions.push_back({nx - 2, ny / 2, k, 0.0});
  prod.control = WellControl::kBhp;
  prod.target = 2.5e7;
  Well mat;
  mat.name = "MATRIX";
  mat.completions = {{nx / 2, 1, 0, 0.0}};
  mat.control = WellControl::kRate;
  mat.target = -1e-9;
  c.wells = {inj, prod, mat};
  return c;
}

}  // namespace

TEST(BuiltinVerification, MassBalanceToRoundOffAcrossContrast) {
  const Contrast c = contrast_case(30, 30, 3);
  // Without refinement and with the default (refine while the balance is above 1e-12).
  for (const int refinements : {0, 2}) {
    BuiltinOptions opt;
    opt.max_refinements = refinements;
    BuiltinModel model(c.grid, Fluid{1e-3, 1e-9, 3e7}, c.wells, opt);
    const double fip0 = model.fluid_in_place();
    double injected = 0, worst = 0;
    // Time steps from 1 s to 1e6 s, back down, a mode switch half-way.
    std::vector<double> dts;
    for (double dt = 1; dt <= 1e6; dt *= 10) dts.insert(dts.end(), 3, dt);
    for (double dt = 1e6; dt >= 1; dt /= 100) dts.push_back(dt);
    int s = 0;
    for (double dt : dts) {
      if (s++ == static_cast<int>(dts.size()) / 2) {
        model.set_control(1, WellControl::kRate, -1.5e-5);
        model.set_control(0, WellControl::kBhp, 3.2e7);
      }
      const StepReport r = model.step(dt);
      injected += r.injected;
      worst = std::max(worst, r.mass_balance_error);
      EXPECT_LE(r.mass_balance_error, tol::kBuiltinMassBalance) << "step " << s << ", dt " << dt;
    }
    const double global = std::abs(model.fluid_in_place() - fip0 - injected) / std::abs(injected);
    std::printf(
        "1e8 contrast, 30x30x3, %zu steps (dt 1 s .. 1e6 s, mode switch), %d "
        "refinement(s) max: worst step mass balance %.2e, whole run %.2e, solves %ld\n",
        dts.size(), refinements, worst, global, model.stats().solves);
    EXPECT_LE(global, tol::kBuiltinMassBalance);
  }
}

TEST(BuiltinVerification, RestartTenPlusTenEqualsTwenty) {
  const Contrast c = contrast_case(20, 16, 2);
  const Fluid fluid{1e-3, 1e-9, 3e7};
  const double dt = 3600;
  BuiltinModel straight(c.grid, fluid, c.wells);
  const Series full = straight.run(std::vector<double>(20, dt));

  BuiltinModel first(c.grid, fluid, c.wells);
  first.run(std::vector<double>(10, dt));
  const State saved = first.state();
  BuiltinModel second(c.grid, fluid, c.wells);  // a fresh model, as the EnKF would start
  second.set_state(saved);
  const Series tail = second.run(std::vector<double>(10, dt));

  double dp = 0, dq = 0, dbhp = 0, dtime = 0;
  for (int s = 0; s < 10; ++s) {
    dtime = std::max(dtime, std::abs(tail.time[s] - full.time[10 + s]));
    for (std::size_t cell = 0; cell < tail.pressure[s].size(); ++cell)
      dp = std::max(dp, std::abs(tail.pressure[s][cell] - full.pressure[10 + s][cell]) /
                            std::abs(full.pressure[10 + s][cell]));
    for (std::size_t w = 0; w < c.wells.size(); ++w) {
      dq = std::max(
          dq, std::abs(tail.rate[w][s] - full.rate[w][10 + s]) / std::abs(full.rate[w][10 + s]));
      dbhp = std::max(
          dbhp, std::abs(tail.bhp[w][s] - full.bhp[w][10 + s]) / std::abs(full.bhp[w][10 + s]));
    }
  }
  std::printf(
      "restart 10 + 10 vs 20 steps: max relative difference pressure %.2e, rate %.2e, "
      "BHP %.2e, time %.2e s\n",
      dp, dq, dbhp, dtime);
  EXPECT_LE(dp, tol::kRoundOff);
  EXPECT_LE(dq, tol::kRoundOff);
  EXPECT_LE(dbhp, tol::kRoundOff);
  EXPECT_EQ(dtime, 0.0);

  // The same model restarted from an earlier state (EnKF: edit and re-run) also agrees.
  straight.set_state(saved);
  const Series again = straight.run(std::vector<double>(10, dt));
  EXPECT_EQ(again.pressure.back(), tail.pressure.back());
}

TEST(BuiltinVerification, TimingsFor20To200Grids) {
  // Forward-model cost (issue 4 benchmark, printed here; bench/ has no built-in entry yet):
  // one rate injector and one BHP producer in opposite corners, 20 steps of one day.
  std::printf("built-in forward model, 20 steps, 2D grids of 10 m cells (wall time, s):\n");
  std::printf("  %9s %8s %10s %10s %10s %10s %10s\n", "grid", "cells", "setup", "factor", "solve",
              "20 steps", "total");
  for (const int n : {20, 100, 200}) {
    const auto t0 = std::chrono::steady_clock::now();
    const Grid g = Grid::uniform(n, n, 1, 10, 10, 10, kPerm, kPhi);
    Well inj;
    inj.name = "INJ";
    inj.completions = {{0, 0, 0, 0.0}};
    inj.target = 1e-3;
    Well prod;
    prod.name = "PROD";
    prod.completions = {{n - 1, n - 1, 0, 0.0}};
    prod.control = WellControl::kBhp;
    prod.target = 2e7;
    BuiltinModel model(g, Fluid{kMu, kCt, 2.5e7}, {inj, prod});
    const double setup = seconds_since(t0);
    const auto t1 = std::chrono::steady_clock::now();
    const Series s = model.run(std::vector<double>(20, 86400), false);
    const double run = seconds_since(t1);
    double worst = 0;
    for (double e : s.mass_balance_error) worst = std::max(worst, e);
    std::printf("  %4dx%-4d %8d %10.4f %10.4f %10.4f %10.4f %10.4f   (mass balance %.1e)\n", n, n,
                n * n, setup, model.timer().get("factorize"), model.timer().get("solve"), run,
                setup + run, worst);
    EXPECT_LE(worst, tol::kBuiltinMassBalance);
    EXPECT_EQ(model.stats().factorizations, 1);
  }
}
