// [integration] SPE9 (three-phase black oil) through OPM Flow for real with a small
// ensemble: cases/spe9/reduced.yaml (8 members, 5 ln permeability multipliers of layer
// groups, 51 summary vectors at 6 report steps, ES-MDA with alpha 2, 2, members as `assim
// member` processes on the local queue, each running `flow` on its own edited deck).
// The full case (12 members, 12 report steps, 4 assimilations, forecast) is
// integration_spe9_full_slow.cpp. Measured values are in cases/spe9/README.md.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "assim/driver.hpp"
#include "common/process.hpp"
#include "support/opm.hpp"

namespace fs = std::filesystem;

namespace {
using fracpipe::test::have_flow;
}  // namespace

TEST(AssimSpe9, ReducedEnsembleThroughOpmFlowFitsTheDataAndTheProducingLayers) {
  if (!have_flow()) GTEST_SKIP() << "OPM Flow (flow) not installed";
  const std::string out = (fs::temp_directory_path() / "assim_integration_spe9").string();
  fs::remove_all(out);
  const auto s = assim::run_case(std::string(FRACPIPE_SOURCE_DIR) + "/cases/spe9/reduced.yaml", out,
                                 std::string(FRACPIPE_BINARY_DIR) + "/assim/assim");
  std::cout << "parameter rms " << s["parameter_rms_initial"] << " -> " << s["parameter_rms_final"]
            << ", data rms " << s["data_rms_initial"] << " -> " << s["data_rms_final"]
            << " sd, iterations " << s["iterations"].dump() << ", posterior mean "
            << s["posterior_mean_ln_multipliers"].dump() << ", " << s["seconds"] << " s\n";
  EXPECT_EQ(s["forward"], "opm");
  EXPECT_TRUE(s["failed_members"].empty()) << s["failed_members"].dump();
  ASSERT_EQ(s["iterations"].size(), 2u);
  EXPECT_LT(s["iterations"][1]["predicted_misfit_sd"].get<double>(),
            s["iterations"][0]["predicted_misfit_sd"].get<double>());
  // Measured 2026-12-13 (load ~7, 78 s in the driver, 99 s the test): predicted misfit
  // 6.88 -> 2.13 sd, re-run data RMS 6.40 -> 1.28 sd; ln multipliers of layers 1-3 and 4-6
  // (the producers are completed in 2-4) 0.0002 and -0.007 (truth 0). With 8 members and
  // 60 days of data the deeper groups are not resolved: layers 7-9 and 10-12 moved to
  // -0.51 and +0.85 (a compensating pair), so the RMS over all five groups rose 0.20 ->
  // 0.45; the full case (12 members, 120 days, 4 assimilations) recovers all five to 0.03
  // (integration_spe9_full_slow.cpp). Asserted here: what 8 members and 60 days can do.
  EXPECT_LT(s["data_rms_final"].get<double>(), 0.5 * s["data_rms_initial"].get<double>());
  EXPECT_NEAR(s["posterior_mean_ln_multipliers"][0].get<double>(), 0.0, 0.1);
  EXPECT_NEAR(s["posterior_mean_ln_multipliers"][1].get<double>(), 0.0, 0.1);
  // each member ran flow on its own deck with the multipliers
  EXPECT_TRUE(fs::exists(out + "/members/0/MEMBER.DATA"));
  EXPECT_TRUE(fs::exists(out + "/members/0/out/MEMBER.SMSPEC"));
  EXPECT_TRUE(fs::exists(out + "/assim.h5"));
}
