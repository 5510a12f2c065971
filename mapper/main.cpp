// mapper: thin main. Parses the command line, calls the library, reports errors
// (exit 2: invalid input, nothing written; exit 1: failure while running).
#include <iostream>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "common/error.hpp"
#include "common/log.hpp"
#include "common/version.hpp"
#include "mapper/run.hpp"

int main(int argc, char** argv) {
  CLI::App app{"mapper: fractures -> zigzag conductivity grid, OpenFOAM case, Eclipse deck"};
  app.set_version_flag("--version", std::string("mapper ") + common::version());
  app.require_subcommand(1);
  std::string map_path, out_dir;
  bool quiet = false;
  auto* run = app.add_subcommand(
      "run", "Map fractures and write DIR/grid.h5, grid.xdmf, summary.json (+ decks)");
  run->add_option("map", map_path, "Map YAML")->required();
  run->add_option("--out", out_dir, "Output folder")->required();
  run->add_flag("--quiet", quiet, "Warnings and errors only");
  auto* check = app.add_subcommand("check", "Validate a map file without running it");
  check->add_option("map", map_path, "Map YAML")->required();
  auto* keys = app.add_subcommand("keys", "Print the map key reference (markdown)");
  CLI11_PARSE(app, argc, argv);

  common::setup_logging("mapper", quiet);
  try {
    if (keys->parsed()) {
      std::cout << mapper::map_schema().reference_markdown("mapper map keys");
      return 0;
    }
    const mapper::MapJob job = mapper::load_map(map_path);
    if (check->parsed()) {
      std::cout << map_path << ": valid map file\n";
      return 0;
    }
    spdlog::debug("effective configuration:\n{}", job.effective);
    mapper::run_to_folder(job, out_dir);
    return 0;
  } catch (const common::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "mapper: error: " << e.what() << "\n";
    return 1;
  }
}
