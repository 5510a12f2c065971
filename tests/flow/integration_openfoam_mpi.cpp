// fracpipeDarcyFoam on 2 MPI processes (issue 6): the same small case run serial and with
// decomposePar + mpirun -np 2 fracpipeDarcyFoam -parallel + reconstructPar (through the
// runner, Options::processors = 2) gives the same well rates, flowing pressures and
// pressure fields. The case has the three kinds of well the solver treats differently: a
// single-cell rate well (an exact source on one processor), a BHP well, and a multi-cell
// rate well along the grid's diagonal, which any two-way split cuts, so its flowing
// pressure comes from sums over both processors. Also: wells given by points (cell
// centres, located with findCell per processor) instead of labels, output written once
// (by the master, in the case folder), and a parallel restart 5 + 5 = the serial 10 steps.
//
// Real Debian OpenFOAM v1912 and Open MPI 4.1. Open MPI refuses to run as root unless
// OMPI_ALLOW_RUN_AS_ROOT=1 and OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 are set (its documented
// switches); this test sets them when it runs as root, and sets
// OMPI_MCA_rmaps_base_oversubscribe=1 (the environment form of mpirun --oversubscribe) so
// that 2 processes start even where Open MPI counts fewer free slots. The runner itself
// sets neither.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/fs.hpp"
#include "flow/builtin.hpp"
#include "flow/grid.hpp"
#include "flow/openfoam.hpp"

namespace fs = std::filesystem;
namespace foam = flow::openfoam;

namespace {

// Both runs solve every step to OpenFOAM's normalised residual 1e-10 (PCG), with
// different preconditioners (serial: DIC of the whole matrix; parallel: DIC per processor,
// block Jacobi across the cut) and different summation orders, so they differ by the
// iterative solvers' errors only, not by the discretisation: measured 4.0e-10 of the
// drawdown on pressures, 1.5e-10 on rates and BHPs (2026-12-14). The bar, 1e-8 of the
// drawdown scale (0.02 Pa of 2e6 Pa), is the solver tolerance times a margin of 100 for
// the matrix's conditioning; a wrong term at the cut is far above it (processor-boundary
// faces given the wall coefficient instead of the harmonic average: measured 5.4e-3).
constexpr double kAgreement = 1e-8;

constexpr double kP0 = 2.0e7;      // Pa
constexpr double kBhp = 1.8e7;     // Pa, producer
constexpr double kDt = 3600.0;     // s
constexpr double kRate = 2.0e-4;   // m^3/s, single-cell injector
constexpr double kHRate = 1.0e-4;  // m^3/s, diagonal (multi-cell) injector
constexpr int kN = 24;
constexpr int kSteps = 10;

std::string temp_dir(const std::string& tag) {
  std::string pattern = (fs::temp_directory_path() / ("fracpipe-mpi-" + tag + "-XXXXXX")).string();
  if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
  return pattern;
}

foam::Case make_case(int steps) {
  foam::Case c;
  flow::Grid g = flow::Grid::uniform(kN, kN, 2, 10.0, 10.0, 5.0, 1e-13, 0.2);
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const int cell = g.index(i, j, k);
        const double s = std::sin(0.7 * i + 0.3 * k) * std::cos(0.45 * j);
        g.kx[cell] = 1e-13 * std::pow(10.0, s);
        g.ky[cell] = 0.5 * g.kx[cell];
        g.kz[cell] = 0.1 * g.kx[cell];
        g.porosity[cell] = 0.15 + 0.05 * std::cos(0.3 * i + 0.2 * j);
        if (j == 12 && i >= 4 && i <= 19) g.kx[cell] = g.ky[cell] = 1e-11;  // a fracture
      }
  c.grid = g;
  c.fluid.viscosity = 1e-3;
  c.fluid.total_compressibility = 1e-9;
  c.fluid.reference_pressure = kP0;
  flow::Well inj;
  inj.name = "INJ";
  inj.completions = {{3, 4, 0, 0.0}};
  inj.control = flow::WellControl::kRate;
  inj.target = kRate;
  flow::Well prod;
  prod.name = "PROD";
  prod.completions = {{20, 19, 0, 0.0}, {20, 19, 1, 0.0}};
  prod.control = flow::WellControl::kBhp;
  prod.target = kBhp;
  flow::Well h;
  h.name = "H";
  for (int i = 2; i < kN - 2; ++i) h.completions.push_back({i, i, 1, 0.0});
  h.control = flow::WellControl::kRate;
  h.target = kHRate;
  c.wells = {inj, prod, h};
  c.dt = kDt;
  c.steps = steps;
  return c;
}

bool have_solver() {
  return !foam::solver_path().empty() && fs::exists(foam::solver_path());
}

bool have_mpirun() {
  return std::system("command -v mpirun >/dev/null 2>&1") == 0;
}

void mpi_environment() {
  if (geteuid() == 0) {
    setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
    setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  }
  setenv("OMPI_MCA_rmaps_base_oversubscribe", "1", 1);
}

struct Worst {
  double pressure = 0, rate = 0, bhp = 0;
};

// Largest differences of b against a, relative to the drawdown scale (pressures, BHPs)
// and to the injected rate (rates).
Worst compare(const flow::Series& a, const flow::Series& b) {
  EXPECT_EQ(a.well_names, b.well_names);
  EXPECT_EQ(a.time.size(), b.time.size());
  EXPECT_EQ(a.pressure.size(), b.pressure.size());
  Worst w;
  const double dp = kP0 - kBhp;
  for (std::size_t s = 0; s < std::min(a.pressure.size(), b.pressure.size()); ++s) {
    EXPECT_EQ(a.pressure[s].size(), b.pressure[s].size());
    for (std::size_t c = 0; c < std::min(a.pressure[s].size(), b.pressure[s].size()); ++c)
      w.pressure = std::max(w.pressure, std::abs(a.pressure[s][c] - b.pressure[s][c]) / dp);
  }
  for (std::size_t k = 0; k < std::min(a.rate.size(), b.rate.size()); ++k) {
    EXPECT_EQ(a.rate[k].size(), b.rate[k].size());
    for (std::size_t s = 0; s < std::min(a.rate[k].size(), b.rate[k].size()); ++s) {
      w.rate = std::max(w.rate, std::abs(a.rate[k][s] - b.rate[k][s]) / kRate);
      w.bhp = std::max(w.bhp, std::abs(a.bhp[k][s] - b.bhp[k][s]) / dp);
    }
  }
  return w;
}

// Processor numbers the log names for well NAME ("[1] Well H: ..." lines of Pout).
std::set<int> well_processors(const std::string& log, const std::string& name) {
  std::set<int> out;
  const std::regex re("\\[([0-9]+)\\] Well " + name + ":");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), re); it != std::sregex_iterator();
       ++it)
    out.insert(std::stoi((*it)[1]));
  return out;
}

// Replaces every `cells ( ... );` of constant/wells by `points ( (x y z) ... );`, the cell
// centres of the grid.
void wells_by_points(const std::string& dir, const flow::Grid& g) {
  const std::string path = dir + "/constant/wells";
  std::string text = common::read_file(path);
  std::string out;
  std::size_t pos = 0;
  for (std::size_t at; (at = text.find("cells (", pos)) != std::string::npos;) {
    const std::size_t end = text.find(");", at);
    out += text.substr(pos, at - pos) + "points (";
    std::istringstream labels(text.substr(at + 7, end - at - 7));
    for (long c; labels >> c;) {
      const int i = c % g.nx, j = (c / g.nx) % g.ny, k = c / (g.nx * g.ny);
      char buf[160];
      std::snprintf(buf, sizeof buf, " (%.17g %.17g %.17g)", g.origin[0] + (i + 0.5) * g.dx,
                    g.origin[1] + (j + 0.5) * g.dy, g.origin[2] + (k + 0.5) * g.dz);
      out += buf;
    }
    out += " );";
    pos = end + 2;
  }
  out += text.substr(pos);
  common::write_file_atomic(path, out);
}

#define REQUIRE_MPI()                                                                  \
  if (!have_solver())                                                                  \
    GTEST_SKIP() << "fracpipeDarcyFoam not built: run flow/openfoam/fetch_headers.sh " \
                    "and reconfigure";                                                 \
  if (!have_mpirun()) GTEST_SKIP() << "no mpirun (Debian: openmpi-bin)";               \
  mpi_environment()

}  // namespace

TEST(OpenFoamMpi, TwoProcessorsMatchSerial) {
  REQUIRE_MPI();
  const std::string serial = temp_dir("serial"), par = temp_dir("par2");
  const foam::Case c = make_case(kSteps);

  foam::write_case(serial, c);
  const auto t0 = std::chrono::steady_clock::now();
  foam::run(serial);
  const double serial_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const flow::Series s = foam::read_results(serial);

  foam::Options o;
  o.processors = 2;
  foam::write_case(par, c, o);
  EXPECT_EQ(foam::case_processors(par), 2);
  const foam::RunInfo pi = foam::run(par);
  EXPECT_EQ(pi.processors, 2);
  const flow::Series p = foam::read_results(par);

  const std::string log = common::read_file(pi.log);
  EXPECT_NE(log.find("nProcs : 2"), std::string::npos) << log.substr(0, 2000);
  // The diagonal well is cut by the decomposition: both processors hold some of it, so
  // its flowing pressure needs the reduced sums. The single-cell ones live on one each.
  EXPECT_EQ(well_processors(log, "H"), (std::set<int>{0, 1})) << log.substr(0, 4000);
  EXPECT_EQ(well_processors(log, "INJ").size(), 1u);
  EXPECT_EQ(well_processors(log, "PROD").size(), 1u);

  ASSERT_EQ(s.time.size(), static_cast<std::size_t>(kSteps));
  ASSERT_EQ(p.time.size(), static_cast<std::size_t>(kSteps));
  ASSERT_EQ(p.pressure.size(), static_cast<std::size_t>(kSteps));  // reconstructed folders
  ASSERT_EQ(p.pressure[0].size(), static_cast<std::size_t>(c.grid.cells()));
  const Worst w = compare(s, p);
  std::printf(
      "serial %.2f s (solver), 2 processors %.2f s (decomposePar + mpirun + "
      "reconstructPar); max relative difference: pressure %.3g, rate %.3g, bhp %.3g\n",
      serial_s, pi.seconds, w.pressure, w.rate, w.bhp);
  EXPECT_LT(w.pressure, kAgreement);
  EXPECT_LT(w.rate, kAgreement);
  EXPECT_LT(w.bhp, kAgreement);
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(std::isfinite(p.bhp[k].back()));
  EXPECT_DOUBLE_EQ(p.rate[0][0], kRate);  // the single-cell rate well's exact source
  EXPECT_NEAR(p.rate[2][0], kHRate, 1e-9 * kHRate);
  EXPECT_LT(p.rate[1].back(), 0.0);  // the producer produces
  for (double e : p.mass_balance_error) EXPECT_LT(e, 1e-6);

  // Output once, by the master, in the case folder: one row per well and step.
  EXPECT_FALSE(fs::exists(par + "/processor0/postProcessing"));
  EXPECT_FALSE(fs::exists(par + "/processor1/postProcessing"));
  const std::string csv = common::read_file(par + "/postProcessing/wells.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 3 * kSteps);
  fs::remove_all(serial);
  fs::remove_all(par);
}

TEST(OpenFoamMpi, WellsByPointsAndParallelRestart) {
  REQUIRE_MPI();
  const std::string serial = temp_dir("serial10"), par = temp_dir("points");
  const flow::Series s = foam::run_case(serial, make_case(kSteps));

  // Wells by cell centre, located per processor with findCell; 5 steps, then 5 more from
  // the latest time folder (decomposePar -latestTime of the reconstructed folder).
  foam::Options o;
  o.processors = 2;
  const foam::Case c = make_case(kSteps / 2);
  foam::write_case(par, c, o);
  wells_by_points(par, c.grid);
  ASSERT_NE(common::read_file(par + "/constant/wells").find("points ( ("), std::string::npos);
  foam::run(par);
  foam::extend(par, kSteps / 2);
  foam::run(par);
  const flow::Series p = foam::read_results(par);
  ASSERT_EQ(p.time.size(), static_cast<std::size_t>(kSteps));
  const Worst w = compare(s, p);
  std::printf(
      "points + parallel restart 5 + 5 vs serial 10 steps, max relative difference: "
      "pressure %.3g, rate %.3g, bhp %.3g\n",
      w.pressure, w.rate, w.bhp);
  EXPECT_LT(w.pressure, kAgreement);
  EXPECT_LT(w.rate, kAgreement);
  EXPECT_LT(w.bhp, kAgreement);
  EXPECT_TRUE(fs::exists(par + "/log.fracpipeDarcyFoam.1"));  // the second run's own log
  fs::remove_all(serial);
  fs::remove_all(par);
}
