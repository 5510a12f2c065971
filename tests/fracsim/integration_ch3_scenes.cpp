// Every chapter 3 scene at test resolution (cases/ch3/test/, radii 1.6-2.4 ft, ~2 600 discs)
// run as a user runs it, `fracsim run SCENE --out DIR`, then drawn by
// fracsim/plot_fracsim.py (issue 3, deliverable 7). Each scene is its own CTest test.
// Asserted per scene:
// - the run reaches the scene's end time (the test scenes do not stop at the boundary) and
//   exits 0;
// - fluid is conserved: the worst step's and the cumulative relative balance errors are
//   <= 1e-8 (the project's conservation tolerance), and the final pore pressures are finite;
// - at least one cluster initiates a fracture (3 or more broken bonds: a single break at a
//   perforation is not a fracture);
// - summary.json's effects name the wellbore completion the scene asks for (and only it), and
//   with the liquid cavitating, no pore ends below the cavitation pressure (1 kPa slack);
// - the figure is drawn (exit 0, a PNG of more than 60 kB: the same three axes with nothing
//   in them measured 20.5 kB, the scenes' figures 108-110 kB).
// The trends between scenes are the slow test's (validation_ch3_slow.cpp, 10 303 discs).
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/process.hpp"

namespace fs = std::filesystem;
using fracpipe::test::run_process;
using fracpipe::test::slurp;

namespace {

const std::string kFracsim = FRACPIPE_BINARY_DIR "/fracsim/fracsim";
const std::string kPython = "/usr/bin/python3";
const fs::path kScenes = FRACPIPE_SOURCE_DIR "/cases/ch3/test";

// A scene by its file's stem. Printed bare, so that CTest names each test after its scene
// (gtest_discover_tests puts the printed parameter in place of the index).
struct Ch3Case {
  std::string name;
};
void PrintTo(const Ch3Case& c, std::ostream* os) {
  *os << c.name;
}

std::vector<Ch3Case> scene_names() {
  std::vector<Ch3Case> names;
  for (const auto& e : fs::directory_iterator(kScenes))
    if (e.path().extension() == ".yaml") names.push_back({e.path().stem().string()});
  std::sort(names.begin(), names.end(),
            [](const Ch3Case& a, const Ch3Case& b) { return a.name < b.name; });
  return names;
}

// The value of `key: VALUE` in the scene's `time:` line, e.g. "end" -> 180 (seconds as
// the test scenes write them).
double time_key(const std::string& text, const std::string& key) {
  const std::size_t line = text.find("\ntime:");
  if (line == std::string::npos) return NAN;
  const std::size_t at = text.find(key + ":", line);
  if (at == std::string::npos) return NAN;
  return std::stod(text.substr(at + key.size() + 1));
}

class Ch3Scene : public ::testing::TestWithParam<Ch3Case> {};

TEST_P(Ch3Scene, RunsToItsEndConservesFluidAndDrawsItsFigure) {
  const std::string name = GetParam().name;
  const fs::path scene = kScenes / (name + ".yaml");
  const fs::path dir = fs::path(FRACPIPE_BINARY_DIR) / "test-tmp" / "ch3_scenes" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path out = dir / "out";
  const int rc = run_process({kFracsim, "run", scene.string(), "--out", out.string(), "--quiet"},
                             dir / "fracsim.log", dir / "fracsim.log");
  ASSERT_EQ(rc, 0) << name << ": fracsim failed; log:\n" << slurp(dir / "fracsim.log");

  std::ifstream in(out / "summary.json");
  const nlohmann::json s = nlohmann::json::parse(in);
  const std::string text = slurp(scene);
  const double end = time_key(text, "end");
  ASSERT_TRUE(std::isfinite(end)) << name << ": no time.end in the scene";
  EXPECT_NEAR(s.at("end_time_s").get<double>(), end, 1e-6 * end)
      << name << ": stopped early: " << s.value("stop_reason", "");

  EXPECT_LE(s.at("mass_balance_relative_error").get<double>(), 1e-8) << name;
  EXPECT_LE(s.at("mass_balance_cumulative_relative_error").get<double>(), 1e-8) << name;
  ASSERT_TRUE(s.at("final_pore_pressure_min_Pa").is_number()) << name << ": not finite";
  ASSERT_TRUE(s.at("final_pore_pressure_max_Pa").is_number()) << name << ": not finite";
  EXPECT_TRUE(std::isfinite(s.at("final_pore_pressure_max_Pa").get<double>())) << name;

  int initiated = 0;
  for (const auto& f : s.at("fractures")) initiated += f.at("broken_bonds").get<int>() >= 3;
  EXPECT_GE(initiated, 1) << name << ": no cluster grew a fracture";

  const auto effects = s.at("effects").get<std::vector<std::string>>();
  auto has = [&](const char* e) {
    return std::find(effects.begin(), effects.end(), e) != effects.end();
  };
  EXPECT_TRUE(has("wells")) << name;
  const bool open_hole = text.find("completion: open_hole") != std::string::npos;
  EXPECT_EQ(has("open_hole_wellbore"), open_hole) << name;
  EXPECT_EQ(has("cemented_wellbore"), text.find("completion: cemented") != std::string::npos)
      << name;
  if (s.contains("cavitation")) {  // fluid.cavitation on (the default): the floor holds
    EXPECT_GE(s.at("final_pore_pressure_min_Pa").get<double>(),
              s.at("cavitation").at("pressure_Pa").get<double>() - 1e3)
        << name;
  }

  const fs::path png = dir / "figure.png";
  const int prc = run_process(
      {kPython, FRACPIPE_SOURCE_DIR "/fracsim/plot_fracsim.py", out.string(), "-o", png.string()},
      dir / "plot.log", dir / "plot.log", {{"PYTHONDONTWRITEBYTECODE", "1"}});
  ASSERT_EQ(prc, 0) << name << ": plot_fracsim.py failed:\n" << slurp(dir / "plot.log");
  ASSERT_TRUE(fs::exists(png)) << name;
  EXPECT_GT(fs::file_size(png), 60u * 1024u) << name;
  fs::remove_all(out);  // ~5 MB a scene; the log and the figure stay
}

INSTANTIATE_TEST_SUITE_P(TestResolution, Ch3Scene, ::testing::ValuesIn(scene_names()));

}  // namespace
