// [validation] Seed section 7.4.1 on the built-in solver, reduced to keep the default suite
// fast (cases/ch7/reduced.yaml: 40 members, 30 + 30 days, three hypotheses: the true
// placement, one block up, a large positive slope; members inline). The full case
// (cases/ch7/accurate.yaml, 200 members, 100 + 100 days) is validation_ch7_full_slow.cpp.
// What the issue asks, each as a number printed by the test:
//   - ln k error (RMS over the true open-fracture cells) falls by at least half,
//   - the data RMS of re-running the updated model falls below the prior model's,
//   - the true hypothesis ranks first by both criteria (re-run RMS, consistency).
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "assim/driver.hpp"
#include "common/fs.hpp"

namespace fs = std::filesystem;

TEST(Ch7Validation, ReducedCaseFindsTheFractureAndRanksTheTrueHypothesisFirst) {
  const std::string out = (fs::temp_directory_path() / "assim_validation_ch7").string();
  fs::remove_all(out);
  const auto s =
      assim::run_case(std::string(FRACPIPE_SOURCE_DIR) + "/cases/ch7/reduced.yaml", out, "");
  std::cout << "data_rms initial " << s["data_rms_initial"] << " final " << s["data_rms_final"]
            << "; parameter_rms initial " << s["parameter_rms_initial"] << " final "
            << s["parameter_rms_final"] << "\n";
  const auto& hyps = s["hypotheses"];
  for (const auto& h : hyps)
    std::cout << h["name"] << ": rms " << h["rms"] << ", consistency " << h["consistency"]
              << ", open-fracture ln k error " << h["open_fracture_error_initial"] << " -> "
              << h["open_fracture_error_final"] << "\n";
  ASSERT_EQ(hyps[0]["name"], "h1_true");
  EXPECT_LE(hyps[0]["open_fracture_error_final"].get<double>(),
            0.5 * hyps[0]["open_fracture_error_initial"].get<double>());
  EXPECT_LT(hyps[0]["rms"].get<double>(), s["data_rms_initial"].get<double>());
  EXPECT_EQ(s["best_hypothesis"], "h1_true");
  EXPECT_EQ(s["best_by_consistency"], "h1_true");
  EXPECT_TRUE(s["failed_members"].empty());
  EXPECT_TRUE(fs::exists(out + "/assim.h5"));
}
