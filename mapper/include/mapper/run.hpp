#pragma once
// mapper run MAP.yaml --out DIR: the declared map keys and the whole run.
#include <string>

#include <nlohmann/json.hpp>

#include "common/config.hpp"
#include "mapper/deck.hpp"
#include "mapper/fractures.hpp"
#include "mapper/mapping.hpp"

namespace mapper {

const common::Schema& map_schema();

struct MapJob {
  std::string file, text, effective;  // MAP.yaml, as read, with defaults
  std::string fracture_file;          // resolved against the map file's folder
  double min_aperture = 0;
  std::string model = "zigzag";  // zigzag | planar
  GridSpec grid;
  Matrix matrix;
  MapOptions options;
  bool openfoam = false, eclipse = false;
  std::string case_name = "CASE";
  BlackOil black_oil;
  WellSpec well;
  Schedule schedule;
  double viscosity = 1e-3, total_compressibility = 1e-9;  // OpenFOAM single phase
};

// Validates the map file (common::InputError with FILE:LINE: key) and returns the job.
MapJob load_map(const std::string& path);

// Reads the fractures, maps them and writes DIR (atomically, common::OutputDir). Every
// input check (fracture file, grid, fractures outside it) runs before DIR is touched.
// Returns summary.json's content.
nlohmann::json run_to_folder(const MapJob& job, const std::string& out_dir);

}  // namespace mapper
