// [integration, slow] cases/spe9/spe9.yaml through OPM Flow: 12 members, 5 ln permeability
// multipliers (layer groups of three), the injector's rate and the producers' BHP and oil
// rate at 12 report steps (612 data), ES-MDA with alphas 9.33, 7, 4, 2, then 6 report steps
// of forecast by re-running the prior and posterior means. Truth: the published deck
// (multipliers 1). The numbers measured here are in cases/spe9/README.md.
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

TEST(AssimSpe9Full, EsmdaThroughOpmFlowRecoversTheLayerMultipliers) {
  if (!have_flow()) GTEST_SKIP() << "OPM Flow (flow) not installed";
  const std::string out = (fs::temp_directory_path() / "assim_integration_spe9_full").string();
  fs::remove_all(out);
  const auto s = assim::run_case(std::string(FRACPIPE_SOURCE_DIR) + "/cases/spe9/spe9.yaml", out,
                                 std::string(FRACPIPE_BINARY_DIR) + "/assim/assim");
  std::cout << "parameter rms " << s["parameter_rms_initial"] << " -> " << s["parameter_rms_final"]
            << ", data rms " << s["data_rms_initial"] << " -> " << s["data_rms_final"]
            << " sd, forecast rms " << s["forecast_rms_initial"] << " -> "
            << s["forecast_rms_final"] << " sd, iterations " << s["iterations"].dump()
            << ", posterior mean " << s["posterior_mean_ln_multipliers"].dump() << ", "
            << s["seconds"] << " s\n";
  EXPECT_TRUE(s["failed_members"].empty()) << s["failed_members"].dump();
  ASSERT_EQ(s["iterations"].size(), 4u);
  // Measured 2026-12-13 (load 7 on 2 cores, 5.6 min): parameter RMS of the mean 0.142 ->
  // 0.0149, every group within 0.03 of the truth, posterior sd 0.001-0.026 (prior
  // 0.36-0.69); predicted misfit 7.77, 1.88, 0.98, 0.97 sd; re-run data RMS 4.20 -> 0.97 sd
  // (the noise floor is 1); forecast RMS against the noise-free truth 5.67 -> 0.106 sd.
  const auto& it = s["iterations"];
  EXPECT_LT(it[1]["predicted_misfit_sd"].get<double>(), it[0]["predicted_misfit_sd"].get<double>());
  EXPECT_LT(it[3]["predicted_misfit_sd"].get<double>(), it[1]["predicted_misfit_sd"].get<double>());
  EXPECT_LE(s["parameter_rms_final"].get<double>(), 0.5 * s["parameter_rms_initial"].get<double>());
  for (double m : s["posterior_mean_ln_multipliers"]) EXPECT_NEAR(m, 0.0, 0.1);
  EXPECT_LT(s["data_rms_final"].get<double>(), 1.5);
  EXPECT_LT(s["data_rms_final"].get<double>(), 0.5 * s["data_rms_initial"].get<double>());
  EXPECT_LE(s["forecast_rms_final"].get<double>(), 0.5 * s["forecast_rms_initial"].get<double>());
}
