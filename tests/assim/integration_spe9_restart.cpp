// [integration] Restart continuity of the sequential EnKF's OPM members on SPE9 (the path
// cases/spe9/enkf.yaml takes between its cycles, assim::opm_forward_from): the published
// deck (every multiplier 1) run uninterrupted over 6 report steps (60 days), against the
// same deck stopped after report step 3 (day 30) and continued for 3 report steps by a new
// deck whose SOLUTION holds the state read from the first run's UNRST (not updated) and
// whose schedule starts at day 30. Both must give the same well data at report steps 4-6
// (the 51 summary vectors of the case) and the same final state.
//
// Why they cannot agree to round-off: the continuation starts again from flow's initial
// time step and with fresh well states (a state deck carries neither), and the state is
// stored in single precision. The size of what that may change is measured by a third
// run: the uninterrupted deck with `--solver-max-time-step-in-days=2`, i.e. the same
// model on other time steps. Asserted: the restart's difference (data, final state) is at
// most 2x that time-step sensitivity (floor 1e-3), and below one measurement sd of every
// key (the EnKF weighs data in sds). Measured 2026-12-14 (flow 2022.10): data 6.4e-3 vs
// 2.9e-2 relative, 0.55 sd at most; details in docs/assim.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "assim/opm_case.hpp"
#include "common/fs.hpp"
#include "common/process.hpp"
#include "support/opm.hpp"

namespace fs = std::filesystem;

namespace {
using fracpipe::test::have_flow;

// max over report steps and keys of |a - b| / scale, scale = max(|b| over the steps, floor)
double max_rel(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double floor,
               Eigen::Index* worst = nullptr) {
  double m = 0;
  for (Eigen::Index k = 0; k < a.cols(); ++k) {
    const double scale = std::max(b.col(k).cwiseAbs().maxCoeff(), floor);
    const double e = (a.col(k) - b.col(k)).cwiseAbs().maxCoeff() / scale;
    if (e > m) {
      m = e;
      if (worst) *worst = k;
    }
  }
  return m;
}
double max_abs(const std::vector<double>& a, const std::vector<double>& b) {
  double m = 0;
  for (std::size_t i = 0; i < a.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}
}  // namespace

TEST(AssimSpe9Restart, StateDeckContinuationReproducesTheUninterruptedRun) {
  if (!have_flow()) GTEST_SKIP() << "OPM Flow (flow) not installed";
  const std::string dir = (fs::temp_directory_path() / "assim_integration_spe9_restart").string();
  fs::remove_all(dir);
  assim::OpmCase c =
      assim::load_opm_case(std::string(FRACPIPE_SOURCE_DIR) + "/cases/spe9/enkf.yaml");
  const Eigen::VectorXd m = Eigen::VectorXd::Zero(c.parameters());
  const auto t0 = std::chrono::steady_clock::now();
  const auto base = assim::opm_forward_from(c, m, 0, 6, nullptr, dir + "/base");
  const auto first = assim::opm_forward_from(c, m, 0, 3, nullptr, dir + "/first");
  ASSERT_EQ(first.state.report_step, 3);
  ASSERT_EQ(first.state.pressure.size(), 9000u);
  ASSERT_EQ(first.state.rs.size(), 9000u);  // SPE9 has DISGAS: RS is part of the state
  ASSERT_EQ(first.state.sgas.size(), 9000u);
  const auto cont = assim::opm_forward_from(c, m, 3, 3, &first.state, dir + "/cont");
  assim::OpmCase capped = c;
  capped.flow_args.push_back("--solver-max-time-step-in-days=2");
  const auto ref = assim::opm_forward_from(capped, m, 0, 6, nullptr, dir + "/capped");
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // The continuation deck: explicit state, no equilibration, schedule from day 30.
  const std::string deck = common::read_file(dir + "/cont/MEMBER.DATA");
  EXPECT_EQ(deck.find("\nEQUIL"), std::string::npos);
  EXPECT_EQ(deck.find("\nRSVD"), std::string::npos);
  for (const char* kw : {"\nPRESSURE", "\nSWAT", "\nSGAS", "\nRS\n", "\nMULTIPLY", "'BASIC=2'"})
    EXPECT_NE(deck.find(kw), std::string::npos) << kw;
  EXPECT_NE(deck.find("31 'JAN' 2015"), std::string::npos);  // START 1 JAN 2015 + 30 days

  // The first 3 steps of the cut run are the uninterrupted run's (same deck up to END).
  EXPECT_LT(max_rel(first.data, base.data.topRows(3), 1.0), 1e-6);

  const Eigen::MatrixXd b = base.data.bottomRows(3), r = ref.data.bottomRows(3);
  Eigen::Index wr = 0, wt = 0;
  const double e_restart = max_rel(cont.data, b, 1.0, &wr);
  const double e_steps = max_rel(r, b, 1.0, &wt);
  double sd_restart = 0, sd_steps = 0;  // in measurement sds
  Eigen::Index ws = 0, wss = 0;
  for (Eigen::Index k = 0; k < b.cols(); ++k) {
    const double er = (cont.data.col(k) - b.col(k)).cwiseAbs().maxCoeff() / c.data[k].sd;
    const double es = (r.col(k) - b.col(k)).cwiseAbs().maxCoeff() / c.data[k].sd;
    if (er > sd_restart) sd_restart = er, ws = k;
    if (es > sd_steps) sd_steps = es, wss = k;
  }
  // pressure relative to the largest, saturations and RS absolute
  const double pmax = *std::max_element(base.state.pressure.begin(), base.state.pressure.end());
  const double sp_restart = max_abs(cont.state.pressure, base.state.pressure) / pmax;
  const double sp_steps = max_abs(ref.state.pressure, base.state.pressure) / pmax;
  const double sw_restart = max_abs(cont.state.swat, base.state.swat);
  const double sw_steps = max_abs(ref.state.swat, base.state.swat);
  const double sg_restart = max_abs(cont.state.sgas, base.state.sgas);
  const double sg_steps = max_abs(ref.state.sgas, base.state.sgas);
  std::cout << "report steps 4-6, max relative difference from the uninterrupted run over the "
            << c.keys() << " keys: restart " << e_restart << " (" << c.data[wr].key
            << "), 2-day time steps " << e_steps << " (" << c.data[wt].key << ")\n"
            << "in measurement sds: restart " << sd_restart << " (" << c.data[ws].key
            << "), 2-day time steps " << sd_steps << " (" << c.data[wss].key << ")\n"
            << "final state: pressure/max restart " << sp_restart << " steps " << sp_steps
            << "; SWAT restart " << sw_restart << " steps " << sw_steps << "; SGAS restart "
            << sg_restart << " steps " << sg_steps << "\nflow seconds: base " << base.seconds
            << ", first " << first.seconds << ", continuation " << cont.seconds << ", capped "
            << ref.seconds << "; test " << seconds << " s\n";
  for (Eigen::Index k = 0; k < b.cols(); ++k)
    std::cout << c.data[k].key << " base " << b.col(k).transpose() << " restart "
              << cont.data.col(k).transpose() << " capped " << r.col(k).transpose() << "\n";
  EXPECT_LE(e_restart, std::max(2 * e_steps, 1e-3));
  EXPECT_LT(sd_restart, 1.0);
  EXPECT_LE(sp_restart, std::max(2 * sp_steps, 1e-3));
  EXPECT_LE(sw_restart, std::max(2 * sw_steps, 1e-3));
  EXPECT_LE(sg_restart, std::max(2 * sg_steps, 1e-3));
}
