#pragma once
// Whether Debian's OPM Flow (`flow`) can be started: tests that are about it skip otherwise.
#include <exception>
#include <filesystem>
#include <string>

#include "common/process.hpp"

namespace fracpipe::test {

inline bool have_flow() {
  const std::string log =
      (std::filesystem::temp_directory_path() / "assim-which-flow.log").string();
  try {
    return common::run_program({"flow", "--help"}, log) == 0;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace fracpipe::test
