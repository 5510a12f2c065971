// fracsim -> mapper -> OPM Flow / OpenFOAM checkMesh (issue 4): fracsim's output of
// cases/injection_small.yaml goes through `mapper run`; grid.h5 reads back, summary.json
// has its keys, the Eclipse deck runs with OPM Flow and the OpenFOAM case passes checkMesh.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/process.hpp"
#include "flow/grid.hpp"
#include "flow/openfoam.hpp"
#include "flow/opm.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kBin = FRACPIPE_BINARY_DIR;
const fs::path kSrc = FRACPIPE_SOURCE_DIR;

class MapperPipeline : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("mapper_integration_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const fs::path fracsim = kBin / "fracsim" / "fracsim";
    ASSERT_TRUE(fs::exists(fracsim)) << fracsim << " not built";
    ASSERT_EQ(common::run_program(
                  {fracsim.string(), "run", (kSrc / "cases" / "injection_small.yaml").string(),
                   "--out", (dir_ / "fs").string(), "--quiet"},
                  (dir_ / "fracsim.log").string()),
              0)
        << "see " << dir_ / "fracsim.log";
    std::ofstream(dir_ / "map.yaml")
        << "fractures: {file: fs/result.h5, min_aperture: 10 um}\n"
           "grid: {nx: 30, ny: 30, nz: 2, extent: [12 m, 12 m], dz: 0.5 m}\n"
           "matrix: {permeability: 100 nD, kz_ratio: 0.1, porosity: 0.1}\n"
           "output: {openfoam: true, eclipse: true, case_name: SMALL}\n"
           "schedule: {steps: 4, step: 10 d}\n";
    status_ = common::run_program({(kBin / "mapper" / "mapper").string(), "run",
                                   (dir_ / "map.yaml").string(), "--out", (dir_ / "out").string()},
                                  (dir_ / "mapper.log").string());
  }
  static fs::path dir_;
  static int status_;
};
fs::path MapperPipeline::dir_;
int MapperPipeline::status_ = -1;

TEST_F(MapperPipeline, GridAndSummary) {
  ASSERT_EQ(status_, 0) << "see " << dir_ / "mapper.log";
  const flow::Grid g = flow::read_grid_h5((dir_ / "out" / "grid.h5").string());
  EXPECT_EQ(g.nx, 30);
  EXPECT_EQ(g.nz, 2);
  std::ifstream in(dir_ / "out" / "summary.json");
  const auto j = nlohmann::json::parse(in);
  for (const char* k : {"cells", "fracture_cells", "fracture_transmissibility_error",
                        "fracture_pore_volume_error", "version", "seed", "scene_sha256"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["cells"].get<long>(), 1800);
  EXPECT_GT(j["fracture_cells"].get<long>(), 0);
  EXPECT_LT(j["fracture_pore_volume_error"].get<double>(), 1e-12);
  EXPECT_EQ(j["seed"].get<long>(), 7);
  long frac = 0;
  for (int f : g.fracture) frac += f;
  EXPECT_EQ(frac, j["fracture_cells"].get<long>());
  EXPECT_TRUE(fs::exists(dir_ / "out" / "grid.xdmf"));
}

TEST_F(MapperPipeline, EclipseDeckRunsWithOpmFlow) {
  ASSERT_EQ(status_, 0);
  const auto run = flow::opm::run_flow((dir_ / "out" / "eclipse" / "SMALL.DATA").string(),
                                       (dir_ / "opm").string());
  flow::opm::Summary s(run.summary);
  const auto fopt = s.get("FOPT");
  ASSERT_FALSE(fopt.empty());
  EXPECT_GT(fopt.back(), 0.0);
  const auto fpr = s.get("FPR");
  EXPECT_GT(fpr.back(), 1000.0);  // psia: stays above the 1000 psi BHP
}

TEST_F(MapperPipeline, OpenFoamCasePassesCheckMesh) {
  ASSERT_EQ(status_, 0);
  EXPECT_NO_THROW(flow::openfoam::check_mesh((dir_ / "out" / "openfoam").string()));
}

TEST_F(MapperPipeline, BadInputExitsTwoWritingNothing) {
  std::ofstream(dir_ / "bad.yaml") << "fractures: {file: fs/result.h5}\n"
                                      "grid: {nx: 30, ny: 30, extent: [1 m, 1 m]}\n";
  EXPECT_EQ(common::run_program({(kBin / "mapper" / "mapper").string(), "run",
                                 (dir_ / "bad.yaml").string(), "--out", (dir_ / "bad").string()},
                                (dir_ / "bad.log").string()),
            2);
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
  std::ifstream in(dir_ / "bad.log");
  const std::string log((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(log.find("outside the grid"), std::string::npos) << log;
}

}  // namespace
