// assim: thin main. Parses the command line, calls the library, reports errors
// (exit 2: invalid input, nothing written; exit 1: failure while running).
#include <filesystem>
#include <iostream>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "assim/case.hpp"
#include "assim/driver.hpp"
#include "assim/forward.hpp"
#include "assim/opm_case.hpp"
#include "common/error.hpp"
#include "common/log.hpp"
#include "common/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"assim: ensemble Kalman filter with the covariance-matrix method (seed ch. 7)"};
  app.set_version_flag("--version", std::string("assim ") + common::version());
  app.require_subcommand(1);
  std::string case_path, out_dir, member_dir;
  bool quiet = false;
  auto* run = app.add_subcommand("run", "Run the assimilation; writes DIR/assim.h5, summary.json");
  run->add_option("case", case_path, "Assimilation YAML")->required();
  run->add_option("--out", out_dir, "Output folder")->required();
  run->add_flag("--quiet", quiet, "Warnings and errors only");
  auto* resume = app.add_subcommand("resume", "Continue an interrupted run from its checkpoint");
  resume->add_option("dir", out_dir, "Output folder of the run")->required();
  resume->add_flag("--quiet", quiet, "Warnings and errors only");
  auto* check = app.add_subcommand("check", "Validate an assimilation file without running it");
  check->add_option("case", case_path, "Assimilation YAML")->required();
  auto* keys = app.add_subcommand("keys", "Print the key reference (markdown)");
  auto* member = app.add_subcommand("member", "Run one member's forward model (internal)");
  member->add_option("dir", member_dir, "Member folder with input.h5")->required();
  member->group("");  // hidden: the driver starts it through the queue
  CLI11_PARSE(app, argc, argv);

  if (member->parsed()) return assim::member_main(member_dir);
  common::setup_logging("assim", quiet);
  try {
    if (keys->parsed()) {
      std::cout << assim::assim_schema().reference_markdown("assim keys") << "\n"
                << assim::opm_schema().reference_markdown("assim keys, forward: opm");
      return 0;
    }
    const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
    if (check->parsed()) {
      if (assim::is_opm_case_file(case_path))
        (void)assim::load_opm_case(case_path);
      else
        (void)assim::load_case(case_path, true);
      std::cout << case_path << ": valid assimilation file\n";
      return 0;
    }
    if (resume->parsed()) {
      assim::resume_case(out_dir, self);
      return 0;
    }
    assim::run_case(case_path, out_dir, self);
    return 0;
  } catch (const common::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "assim: error: " << e.what() << "\n";
    return 1;
  }
}
