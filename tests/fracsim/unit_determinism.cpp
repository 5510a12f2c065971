// The same scene and seed give the same result, bit for bit (`fracsim run` twice, each with a
// fresh packing cache); another seed gives another rock.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include "support/process.hpp"

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "common/h5.hpp"

extern char** environ;

namespace fs = std::filesystem;

using fracpipe::test::run_process;
using fracpipe::test::slurp;

namespace {

const std::string kFracsim = FRACPIPE_BINARY_DIR "/fracsim/fracsim";

// An 8 m box of r 0.08-0.12 m discs (~1650) under in-situ stress with a pressurised crack
// that breaks a few bonds (9 at seed 7) over 4 load steps; about a second per run.
std::string scene_text(long seed) {
  return "seed: " + std::to_string(seed) +
         "\n"
         "domain: {width: 8 m, height: 8 m}\n"
         "particles: {r_min: 0.08 m, r_max: 0.12 m}\n"
         "rock:\n"
         "  youngs_modulus: 40 GPa\n"
         "  poisson_ratio: 0.2\n"
         "  critical_strain: {mean: 3.0e-4, sd: 3.0e-5}\n"
         "  critical_rotation: {mean: 0.005 rad, sd: 0.0005 rad}\n"
         "stress: {s_hmin: 5 MPa, s_hmax: 8 MPa}\n"
         "cracks:\n"
         "  - {center: [4 m, 4 m], length: 2 m, angle: 90 deg, pressure: 25 MPa}\n"
         "load: {steps: 4}\n";
}

// Every dataset below `group`, recursively (full paths).
void datasets(const common::H5Reader& h, const std::string& group, std::vector<std::string>& out) {
  for (const std::string& name : h.list(group)) {
    const std::string path = group + "/" + name;
    bool is_group = true;
    try {
      h.list(path);
    } catch (const common::RunError&) {
      is_group = false;
    }
    if (is_group)
      datasets(h, path, out);
    else
      out.push_back(path);
  }
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

class Determinism : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(FRACPIPE_BINARY_DIR) / "test-tmp" / "unit_determinism" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) {
      std::error_code ec;
      fs::remove_all(dir_, ec);
    }
  }
  fs::path write_scene(const std::string& name, const std::string& text) {
    const fs::path scene = dir_ / name;
    std::ofstream(scene, std::ios::binary) << text;
    return scene;
  }
  // Runs the scene into dir_/NAME with its own, new packing cache.
  fs::path run(const std::string& name, const fs::path& scene) {
    const fs::path out = dir_ / name;
    const int rc = run_process({kFracsim, "run", scene.string(), "--out", out.string(), "--quiet"},
                               dir_ / (name + ".log"), dir_ / (name + ".log"),
                               {{"FRACPIPE_CACHE", (dir_ / (name + "-cache")).string()}});
    EXPECT_EQ(rc, 0) << slurp(dir_ / (name + ".log"));
    return out;
  }
  fs::path dir_;
};

TEST_F(Determinism, SameSeedIsBitForBit) {
  // One scene file for both runs (its path is recorded in the outputs).
  const fs::path scene = write_scene("scene.yaml", scene_text(7));
  const fs::path a = run("a", scene);
  const fs::path b = run("b", scene);
  ASSERT_TRUE(fs::exists(a / "summary.json") && fs::exists(b / "summary.json"));

  nlohmann::json ja = nlohmann::json::parse(slurp(a / "summary.json"));
  nlohmann::json jb = nlohmann::json::parse(slurp(b / "summary.json"));
  EXPECT_GT(ja.at("events").get<long>(), 0) << "the scene should break bonds";
  EXPECT_GT(ja.at("broken_bonds").get<long>(), 0);
  ja.erase("timing_s");
  jb.erase("timing_s");
  EXPECT_EQ(ja.dump(2), jb.dump(2));
  EXPECT_EQ(slurp(a / "result.xdmf"), slurp(b / "result.xdmf"));

  const common::H5Reader ha((a / "result.h5").string()), hb((b / "result.h5").string());
  std::size_t compared = 0;
  for (const char* group : {"/particles", "/bonds", "/fractures", "/events", "/snapshots"}) {
    std::vector<std::string> la, lb;
    datasets(ha, group, la);
    datasets(hb, group, lb);
    EXPECT_EQ(la, lb) << "datasets under " << group;
    EXPECT_FALSE(la.empty()) << group << " holds no dataset";
    for (const std::string& path : la) {
      if (!hb.exists(path)) continue;
      SCOPED_TRACE(path);
      EXPECT_EQ(ha.shape(path), hb.shape(path));
      bool integer = true;
      std::vector<std::int64_t> ia, ib;
      try {
        ia = ha.read_int(path);
        ib = hb.read_int(path);
      } catch (const common::RunError&) {
        integer = false;
      }
      if (integer) {
        EXPECT_EQ(ia, ib);
      } else {
        EXPECT_TRUE(same_bits(ha.read_double(path), hb.read_double(path))) << "values differ";
      }
      ++compared;
    }
  }
  EXPECT_GE(compared, 20u);
  // The events really are in the file.
  EXPECT_FALSE(ha.read_double("/events/time").empty());
}

TEST_F(Determinism, OtherSeedGivesOtherRock) {
  const fs::path a = run("a", write_scene("seed7.yaml", scene_text(7)));
  const fs::path b = run("b", write_scene("seed8.yaml", scene_text(8)));
  ASSERT_TRUE(fs::exists(a / "result.h5") && fs::exists(b / "result.h5"));
  const common::H5Reader ha((a / "result.h5").string()), hb((b / "result.h5").string());
  const auto xa = ha.read_double("/particles/x"), xb = hb.read_double("/particles/x");
  const auto ya = ha.read_double("/particles/y"), yb = hb.read_double("/particles/y");
  ASSERT_FALSE(xa.empty());
  ASSERT_FALSE(xb.empty());
  EXPECT_FALSE(xa == xb && ya == yb) << "seeds 7 and 8 gave the same particle positions";
  // Not merely a few discs: most positions differ.
  std::size_t same = 0;
  for (std::size_t i = 0; i < std::min(xa.size(), xb.size()); ++i)
    same += xa[i] == xb[i] && ya[i] == yb[i];
  EXPECT_LT(same, xa.size() / 10);
}

}  // namespace
