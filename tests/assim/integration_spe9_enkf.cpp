// [integration] Sequential EnKF on SPE9 through OPM Flow: cases/spe9/enkf.yaml (8 members,
// 5 ln permeability multipliers, 51 summary vectors, 2 cycles of 3 report steps, members as
// `assim member` processes on the local queue). In the second cycle every member restarts
// from its own updated pressure, SWAT, SGAS and RS (a deck whose SOLUTION holds them and
// whose schedule starts at day 30) with its updated multipliers. Asserted: no member fails,
// everything finite, the second cycle's deck is a state restart, the data misfit of the
// re-run posterior mean is not larger than the prior mean's, and the second cycle's
// predicted misfit (members continuing from updated states) is below the first's.
// Measured values are in docs/assim.md and cases/spe9/README.md.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>

#include "assim/driver.hpp"
#include "common/fs.hpp"
#include "common/h5.hpp"
#include "common/process.hpp"
#include "support/opm.hpp"

namespace fs = std::filesystem;

namespace {
using fracpipe::test::have_flow;
}  // namespace

TEST(AssimSpe9Enkf, SequentialEnkfRestartsMembersFromUpdatedStatesAndFitsTheData) {
  if (!have_flow()) GTEST_SKIP() << "OPM Flow (flow) not installed";
  const std::string out = (fs::temp_directory_path() / "assim_integration_spe9_enkf").string();
  fs::remove_all(out);
  const auto s = assim::run_case(std::string(FRACPIPE_SOURCE_DIR) + "/cases/spe9/enkf.yaml", out,
                                 std::string(FRACPIPE_BINARY_DIR) + "/assim/assim");
  std::cout << "parameter rms " << s["parameter_rms_initial"] << " -> " << s["parameter_rms_final"]
            << ", data rms " << s["data_rms_initial"] << " -> " << s["data_rms_final"]
            << " sd, cycles " << s["iterations"].dump() << ", posterior mean "
            << s["posterior_mean_ln_multipliers"].dump() << ", " << s["seconds"] << " s\n";
  EXPECT_EQ(s["forward"], "opm");
  EXPECT_EQ(s["method"], "enkf");
  EXPECT_TRUE(s["failed_members"].empty()) << s["failed_members"].dump();
  ASSERT_EQ(s["iterations"].size(), 2u);
  for (const auto& it : s["iterations"]) {
    EXPECT_TRUE(std::isfinite(it["predicted_misfit_sd"].get<double>()));
    EXPECT_TRUE(std::isfinite(it["max_mean_pressure_change"].get<double>()));
  }
  EXPECT_EQ(s["iterations"][1]["report_steps"], nlohmann::json::array({4, 6}));
  for (const char* k : {"data_rms_initial", "data_rms_final", "parameter_rms_final"})
    EXPECT_TRUE(std::isfinite(s[k].get<double>())) << k;
  for (const auto& v : s["posterior_mean_ln_multipliers"])
    EXPECT_TRUE(std::isfinite(v.get<double>()));
  // Measured 2026-12-14 (load ~1, 51 s in the driver): predicted misfit 6.02 sd (cycle 1,
  // from time zero) -> 2.06 sd (cycle 2, restarted from the updated states); re-run data
  // RMS 6.40 -> 1.11 sd.
  EXPECT_LE(s["data_rms_final"].get<double>(), s["data_rms_initial"].get<double>());
  EXPECT_LT(s["iterations"][1]["predicted_misfit_sd"].get<double>(),
            s["iterations"][0]["predicted_misfit_sd"].get<double>());

  // The second cycle ran a state deck: explicit arrays, no equilibration, from day 30.
  const std::string deck = common::read_file(out + "/members/0/MEMBER.DATA");
  EXPECT_EQ(deck.find("\nEQUIL"), std::string::npos);
  for (const char* kw : {"\nPRESSURE", "\nSWAT", "\nSGAS", "\nRS\n", "31 'JAN' 2015"})
    EXPECT_NE(deck.find(kw), std::string::npos) << kw;
  // and the state it started from is the updated one in the checkpoint
  common::H5Reader in(out + "/members/0/input.h5");
  EXPECT_EQ(in.read_int("/start").at(0), 3);
  const auto p = in.read_double("/state/PRESSURE");
  ASSERT_EQ(p.size(), 9000u);
  for (double x : p) ASSERT_TRUE(std::isfinite(x));
  common::H5Reader a(out + "/assim.h5");
  EXPECT_TRUE(a.exists("/cycles/1/pressure_mean_analysis"));
}
