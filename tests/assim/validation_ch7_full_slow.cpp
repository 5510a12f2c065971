// [validation, slow] Seed section 7.4.1.2 at full size: cases/ch7/accurate.yaml (200
// members, 100 daily updates, 100 days of forecast), members inline: as processes the 20 200
// member runs take ~50 min on this shared 2-core machine, inline ~45 s; the process path
// gives the same numbers (integration_reliability checks run = resume through processes).
// Same criteria as validation_ch7.cpp for the accurate fracture knowledge.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>

#include "assim/driver.hpp"
#include "common/fs.hpp"

namespace fs = std::filesystem;

TEST(Ch7ValidationFull, AccurateKnowledge) {
  const std::string out = (fs::temp_directory_path() / "assim_validation_ch7_full").string();
  fs::remove_all(out);
  std::string text =
      common::read_file(std::string(FRACPIPE_SOURCE_DIR) + "/cases/ch7/accurate.yaml");
  text.replace(text.find("kind: local"), 11, "kind: inline");
  const std::string cfg = (fs::temp_directory_path() / "assim_ch7_full_inline.yaml").string();
  common::write_file_atomic(cfg, text);
  const auto s = assim::run_case(cfg, out, "");
  const auto& h = s["hypotheses"][0];
  std::cout << "data_rms " << s["data_rms_initial"] << " -> " << h["rms"] << "; open error "
            << h["open_fracture_error_initial"] << " -> " << h["open_fracture_error_final"]
            << "; parameter_rms " << s["parameter_rms_initial"] << " -> "
            << s["parameter_rms_final"] << "\n";
  EXPECT_LE(h["open_fracture_error_final"].get<double>(),
            0.5 * h["open_fracture_error_initial"].get<double>());
  EXPECT_LT(h["rms"].get<double>(), s["data_rms_initial"].get<double>());
}
