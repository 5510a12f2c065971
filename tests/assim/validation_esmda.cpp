// [validation] ES-MDA in the driver (update.method: esmda) on the chapter 7 case
// (cases/ch7/esmda.yaml: 40 members, 30 daily data per well, 4 assimilations with
// alpha = 4, the true and the one-block-up hypotheses, built-in model inline). Every
// assimilation re-runs each member from day 0 over the 30 days and updates ln k (and the
// uniform initial pressure, a parameter here: the model's 3100 psi is biased, the truth
// starts at 3000 psi, and a run from time zero cannot correct a state) with all 180 data.
// Measured 2026-12-13: open-fracture ln k error 6.18 -> 0.68, parameter RMS 1.89 -> 0.39,
// re-run data RMS 32.7 -> 1.05 sd (h2_up: 2.84), initial pressure 3005.1 psi, 0.4-0.9 s.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "assim/driver.hpp"
#include "common/h5.hpp"

namespace fs = std::filesystem;

TEST(EsmdaValidation, Ch7ReRunsFromTimeZeroFindTheFractureAndTheInitialPressure) {
  const std::string out = (fs::temp_directory_path() / "assim_validation_esmda").string();
  fs::remove_all(out);
  const auto s =
      assim::run_case(std::string(FRACPIPE_SOURCE_DIR) + "/cases/ch7/esmda.yaml", out, "");
  const auto& hyps = s["hypotheses"];
  for (const auto& h : hyps)
    std::cout << h["name"] << ": rms " << h["rms"] << ", consistency " << h["consistency"]
              << ", open-fracture ln k error " << h["open_fracture_error_initial"] << " -> "
              << h["open_fracture_error_final"] << ", parameter rms " << s["parameter_rms_initial"]
              << " -> " << h["parameter_rms_final"] << ", initial pressure "
              << h["initial_pressure_final_Pa"].get<double>() / 6894.757 << " psi\n";
  EXPECT_EQ(s["method"], "esmda");
  ASSERT_EQ(s["esmda_alphas"].size(), 4u);
  ASSERT_EQ(hyps[0]["name"], "h1_true");
  const auto& h = hyps[0];
  EXPECT_LE(h["open_fracture_error_final"].get<double>(),
            0.5 * h["open_fracture_error_initial"].get<double>());
  EXPECT_LE(h["parameter_rms_final"].get<double>(), 0.5 * s["parameter_rms_initial"].get<double>());
  EXPECT_LT(h["rms"].get<double>(), 0.1 * s["data_rms_initial"].get<double>());
  // 3000 psi within 2 measurement sds (10 psi each); measured 5.1 psi off.
  EXPECT_NEAR(h["initial_pressure_final_Pa"].get<double>() / 6894.757, 3000, 20);
  EXPECT_EQ(s["best_hypothesis"], "h1_true");
  EXPECT_EQ(s["best_by_consistency"], "h1_true");
  EXPECT_TRUE(s["failed_members"].empty());
  // One record per assimilation, each with all 30 x 6 data.
  common::H5Reader r(out + "/assim.h5");
  EXPECT_EQ(r.read_double("/cycles/3/observed").size(), 180u);
  EXPECT_FALSE(r.exists("/cycles/4/observed"));
}
