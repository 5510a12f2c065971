#pragma once
// Helpers shared by the common/ unit tests.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace common_test {

// A fresh, empty folder for the running test: BUILD/test-tmp/common/<Suite>.<Test>.
inline std::string scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(FRACPIPE_BINARY_DIR) / "test-tmp" /
                                    "common" /
                                    (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace common_test
