// A reduced chapter 6 case through the real OPM `flow` (issue 4): Table 6.1 case 1
// (100 nD, 5%, Shmin/SHmax = 0.5) with Table 6.2/6.3 parameters and the 1000 psi BHP, on
// the STAND-IN fractures of cases/ch6/standin_fractures.py (not fracsim output), mapped as
// model 1 (zigzag, nonplanar) and model 2 (planar equivalent), on a coarser grid than
// cases/ch6 (20 x 20 x 2 instead of 40 x 40 x 2) so both runs take seconds. Checks: both
// decks written, flow ran, the summary has FOIP, FOPT, FOPR, FPR, WBHP and WOPR, the oil
// balance FOIP + FOPT is constant (no VAPOIL: the oil in place at t = 0), the recovery
// factor FOPT / FOIP(0) is finite and in (0, 1), the BHP is held at 1000 psi, and
// summary.json records the fracture file's seed and scene. The full study is
// cases/ch6/run_all.sh (README.md there).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/process.hpp"
#include "flow/opm.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kBin = FRACPIPE_BINARY_DIR;
const fs::path kSrc = FRACPIPE_SOURCE_DIR;

// FOIP + FOPT is the oil in place at t = 0 for a deck without VAPOIL. flow's implicit
// solve conserves mass to its tolerance (the summary is written in single precision:
// ~1e-7 relative); 1e-5 leaves room for both.
constexpr double kOilBalance = 1e-5;

std::string map_text(const std::string& model, const std::string& name) {
  return "fractures: {file: standin_sr05.h5, min_aperture: 20 um, porosity: 0.3}\n"
         "grid: {nx: 20, ny: 20, nz: 2, extent: [200 ft, 200 ft], dz: 100 ft}\n"
         "matrix:\n"
         "  permeability: 100 nD\n"
         "  kz_ratio: 0.1\n"
         "  porosity: 0.05\n"
         "  layers:\n"
         "    - {y_min: 100 ft, y_max: 110 ft, permeability: 1 D, porosity: 0.05}\n"
         "mapping: {model: " +
         model + "}\noutput: {openfoam: false, eclipse: true, case_name: " + name +
         "}\n"
         "black_oil: {top: 9000 ft, initial_pressure: 5500 psi, bubble_point: 2800 psi,\n"
         "            api: 42.1, temperature_degF: 245, rock_compressibility: 4e-6 1/psi,\n"
         "            rock_reference_pressure: 3550 psi, water_saturation: 0.16}\n"
         "well: {bhp: 1000 psi, at: [102.5 ft, 102.5 ft]}\n"
         "schedule: {steps: 20, step: 73 d}\n";
}

class ReducedCh6 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("mapper_ch6_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    ASSERT_EQ(common::run_program(
                  {"/usr/bin/python3", (kSrc / "cases" / "ch6" / "standin_fractures.py").string(),
                   dir_.string()},
                  (dir_ / "standin.log").string()),
              0)
        << "see " << dir_ / "standin.log";
  }
  static void TearDownTestSuite() {
    if (!::testing::Test::HasFailure()) fs::remove_all(dir_);
  }
  // mapper run + flow; returns the summary path (OUTPUT_DIR/CASE).
  static std::string run(const std::string& model, const std::string& name) {
    std::ofstream(dir_ / (model + ".yaml")) << map_text(model, name);
    const int rc =
        common::run_program({(kBin / "mapper" / "mapper").string(), "run",
                             (dir_ / (model + ".yaml")).string(), "--out", (dir_ / model).string()},
                            (dir_ / (model + ".mapper.log")).string());
    EXPECT_EQ(rc, 0) << "see " << dir_ / (model + ".mapper.log");
    const fs::path deck = dir_ / model / "eclipse" / (name + ".DATA");
    EXPECT_TRUE(fs::exists(deck)) << deck;
    std::ifstream in(dir_ / model / "summary.json");
    const auto j = nlohmann::json::parse(in);
    EXPECT_EQ(j["seed"].get<long>(), 605);
    EXPECT_EQ(j["model"].get<std::string>(), model);
    EXPECT_FALSE(j["scene_sha256"].get<std::string>().empty());
    // Table 6.3's BHP is below the bubble point; OPM's operability check would shut PROD
    // once the fracture cells at the well near the BHP (cases/ch6/README.md).
    const auto r = flow::opm::run_flow(deck.string(), (dir_ / model / "run").string(),
                                       {"--enable-well-operability-check=false"});
    std::printf("%s: flow %.1f s\n", model.c_str(), r.seconds);
    return r.summary;
  }
  static fs::path dir_;
};
fs::path ReducedCh6::dir_;

struct Result {
  double rf = 0, fpr = 0;
};

Result check(const std::string& summary_path, const std::string& what) {
  flow::opm::Summary s(summary_path);
  for (const char* k : {"FOIP", "FOPT", "FOPR", "FPR", "WBHP:PROD", "WOPR:PROD"})
    EXPECT_TRUE(s.has(k)) << what << ": " << k;
  const auto foip = s.get("FOIP"), fopt = s.get("FOPT"), bhp = s.get("WBHP:PROD");
  EXPECT_FALSE(foip.empty());
  if (foip.empty() || fopt.size() != foip.size()) return {};
  const double oip0 = foip.front() + fopt.front();
  double drift = 0;
  for (std::size_t k = 0; k < foip.size(); ++k)
    drift = std::max(drift, std::abs((foip[k] + fopt[k]) / oip0 - 1));
  EXPECT_LT(drift, kOilBalance) << what;
  Result r;
  r.rf = fopt.back() / oip0;
  r.fpr = s.get("FPR").back();
  EXPECT_TRUE(std::isfinite(r.rf)) << what;
  EXPECT_GT(r.rf, 0.0) << what;
  EXPECT_LT(r.rf, 1.0) << what;
  EXPECT_NEAR(bhp.back(), 1000.0, 1e-3) << what;  // psia, FIELD units; held to the end
  EXPECT_LT(r.fpr, 5500.0) << what;
  std::printf("%s: FOIP(0) %.1f STB, RF %.4f, FPR %.1f psia, oil balance %.1e\n", what.c_str(),
              oip0, r.rf, r.fpr, drift);
  return r;
}

TEST_F(ReducedCh6, PlanarAndNonplanarRunThroughOpmFlow) {
  const Result m1 = check(run("zigzag", "R1_NONPLANAR"), "model 1 (nonplanar)");
  const Result m2 = check(run("planar", "R1_PLANAR"), "model 2 (planar)");
  std::printf("RF model 1 - model 2 = %+.4f\n", m1.rf - m2.rf);
}

}  // namespace
