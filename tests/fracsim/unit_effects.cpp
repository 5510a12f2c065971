// summary.json "effects" lists exactly the physics a scene switched on (fracsim::simulate
// through run_to_folder): a dry mechanical scene is "mechanics" only, with no flow anywhere.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/fs.hpp"
#include "common/h5.hpp"
#include "fracsim/run.hpp"
#include "fracsim/scene.hpp"

namespace fs = std::filesystem;

namespace {

// A tiny valid scene: 6 m box, r 0.2-0.3 m (~150 discs), well under a second.
std::string tiny_scene(const std::string& extra = "") {
  return "seed: 3\n"
         "domain: {width: 6 m, height: 6 m}\n"
         "particles: {r_min: 0.2 m, r_max: 0.3 m, cache: false}\n"
         "rock: {youngs_modulus: 40 GPa, poisson_ratio: 0.2}\n" +
         extra;
}

bool has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

class Effects : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(FRACPIPE_BINARY_DIR) / "test-tmp" / "unit_effects" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) {
      std::error_code ec;
      fs::remove_all(dir_, ec);
    }
  }
  // Runs the scene into dir_/out; returns the summary.json read back from disk.
  nlohmann::json run(const std::string& text, fracsim::RunResult* result = nullptr) {
    const fracsim::Scene scene = fracsim::parse_scene(text, "effects.yaml");
    fracsim::RunOptions opt;
    opt.quiet = true;
    opt.cache_dir = "-";
    fracsim::RunResult r = fracsim::run_to_folder(scene, (dir_ / "out").string(), opt);
    std::ifstream in(dir_ / "out" / "summary.json");
    nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j, r.summary) << "summary.json differs from the in-memory summary";
    if (result) *result = std::move(r);
    return j;
  }
  std::string h5() const { return (dir_ / "out" / "result.h5").string(); }

  fs::path dir_;
};

TEST_F(Effects, DryMechanicalSceneIsMechanicsOnly) {
  fracsim::RunResult r;
  const nlohmann::json j = run(tiny_scene(), &r);
  EXPECT_EQ(j.at("effects"), nlohmann::json::array({"mechanics"}));
  EXPECT_EQ(r.effects, std::vector<std::string>{"mechanics"});
  EXPECT_EQ(j.at("timing_s").at("flow").get<double>(), 0.0);
  EXPECT_FALSE(j.contains("in_situ_stress_Pa"));
  EXPECT_TRUE(j.at("cracks").empty());
  const common::H5Reader h(h5());
  EXPECT_FALSE(h.exists("/flow"));
  const auto root = h.list("/");
  EXPECT_EQ(std::count(root.begin(), root.end(), "flow"), 0);
}

TEST_F(Effects, InSituStressIsAchievedWithinOnePercent) {
  const double sx = 5e6, sy = 8e6;
  const nlohmann::json j = run(tiny_scene("stress: {s_hmin: 5 MPa, s_hmax: 8 MPa}\n"));
  const auto effects = j.at("effects").get<std::vector<std::string>>();
  EXPECT_TRUE(has(effects, "mechanics"));
  EXPECT_TRUE(has(effects, "in_situ_stress"));
  EXPECT_FALSE(has(effects, "flow"));
  EXPECT_FALSE(has(effects, "cracks"));
  EXPECT_FALSE(has(effects, "crack_pressure"));
  EXPECT_EQ(j.at("timing_s").at("flow").get<double>(), 0.0);
  ASSERT_TRUE(j.contains("in_situ_stress_Pa"));
  const double gx = j["in_situ_stress_Pa"].at("s_hmin").get<double>();
  const double gy = j["in_situ_stress_Pa"].at("s_hmax").get<double>();
  EXPECT_NEAR(gx, sx, 0.01 * sx);
  EXPECT_NEAR(gy, sy, 0.01 * sy);
  EXPECT_FALSE(common::H5Reader(h5()).exists("/flow"));
}

TEST_F(Effects, PressurisedCrackAddsCracksAndCrackPressure) {
  const nlohmann::json j =
      run(tiny_scene("cracks:\n"
                     "  - {center: [3 m, 3 m], length: 2 m, angle: 90 deg, pressure: 4 MPa}\n"));
  const auto effects = j.at("effects").get<std::vector<std::string>>();
  EXPECT_EQ(effects.front(), "mechanics");
  EXPECT_TRUE(has(effects, "cracks"));
  EXPECT_TRUE(has(effects, "crack_pressure"));
  EXPECT_FALSE(has(effects, "in_situ_stress"));
  EXPECT_FALSE(has(effects, "flow"));
  EXPECT_EQ(j.at("timing_s").at("flow").get<double>(), 0.0);
  ASSERT_EQ(j.at("cracks").size(), 1u);
  EXPECT_GT(j["cracks"][0].at("cut_bonds").get<long>(), 0);
  EXPECT_FALSE(common::H5Reader(h5()).exists("/flow"));
}

TEST_F(Effects, OpenCrackWithoutPressureHasNoCrackPressure) {
  const nlohmann::json j =
      run(tiny_scene("cracks:\n"
                     "  - {center: [3 m, 3 m], length: 2 m, angle: 90 deg}\n"));
  const auto effects = j.at("effects").get<std::vector<std::string>>();
  EXPECT_TRUE(has(effects, "cracks"));
  EXPECT_FALSE(has(effects, "crack_pressure"));
}

// A well names its completion: the cement rule (held casing, the wellbore particles' bonds
// unbreakable, fluid only at the perforations) runs only for cemented wells.
TEST_F(Effects, WellsNameTheirCompletion) {
  for (const char* completion : {"cemented", "open_hole"}) {
    std::string text =
        common::read_file(FRACPIPE_SOURCE_DIR "/cases/ch3/test/six_clusters_cemented.yaml");
    const std::size_t at = text.find("completion: cemented");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 20, std::string("completion: ") + completion);
    const std::size_t t = text.find("\ntime:");
    text = text.substr(0, t + 1) + "time: {end: 0.5 s, step: 0.5 s}" +
           text.substr(text.find('\n', t + 1));
    const auto effects = run(text).at("effects").get<std::vector<std::string>>();
    EXPECT_TRUE(has(effects, "wells"));
    const bool cemented = std::string(completion) == "cemented";
    EXPECT_EQ(has(effects, "cemented_wellbore"), cemented) << completion;
    EXPECT_EQ(has(effects, "open_hole_wellbore"), !cemented) << completion;
  }
}

}  // namespace
