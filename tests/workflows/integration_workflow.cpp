// workflow run with the real executables (issue 6): the quickstart workflow runs
// (fracsim -> mapper -> fracpipeDarcyFoam; mapper -> assim), a second run skips every stage,
// changing one input's content reruns only what depends on it (touching without a change reruns
// nothing), --force reruns all, a failing stage reports its exit status and log and stops
// the stages after it, cycles and unknown references are located errors, and the example
// Makefile gives the same files as the workflow.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "common/h5.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using fracpipe::test::run_process;
using fracpipe::test::slurp;

namespace {

const fs::path kSrc = FRACPIPE_SOURCE_DIR;
const fs::path kBin = FRACPIPE_BINARY_DIR;
const fs::path kWorkflow = kBin / "workflows" / "workflow";
const char* const kQuickstartStages[] = {"frac",  "frac_figure",  "map",  "map_figure",
                                         "darcy", "darcy_figure", "mask", "enkf"};
// The figures the quickstart draws (folder/file), each a PNG the runner lists at the end.
const char* const kQuickstartFigures[] = {
    "frac_figure/fractures.png",    "frac_figure/fields.png",      "frac_figure/wellbore.png",
    "frac_figure/events.png",       "map_figure/grid.png",         "darcy_figure/production.png",
    "enkf/figures/ln_k_mapped.png", "enkf/figures/fans_mapped.png"};

// A PNG file: its 8-byte signature, and more than a header (an empty plot is ~5 kB).
bool is_png(const fs::path& p) {
  if (!fs::exists(p)) return false;
  const std::string head = slurp(p).substr(0, 8);
  return head == "\x89PNG\r\n\x1a\n" && fs::file_size(p) > 5000;
}

struct Result {
  int status = -1;
  std::string out, err;
};

class Workflow : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::path(FRACPIPE_BINARY_DIR) / "test-tmp" / "workflows" / info->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    ASSERT_TRUE(fs::exists(kWorkflow)) << kWorkflow << " not built";
  }
  void TearDown() override {
    if (!HasFailure()) {
      std::error_code ec;
      fs::remove_all(dir_, ec);
    }
  }
  Result workflow(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {kWorkflow.string()};
    argv.insert(argv.end(), args.begin(), args.end());
    const fs::path o = dir_ / "stdout.txt", e = dir_ / "stderr.txt";
    Result r;
    r.status = run_process(argv, o, e);
    r.out = slurp(o);
    r.err = slurp(e);
    return r;
  }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  // "NAME  OUTCOME" from the summary the runner prints at the end.
  static std::string outcome(const Result& r, const std::string& stage) {
    const std::regex line("\\n  " + stage + " +(ran|skipped \\(up to date\\)|FAILED|not run)");
    std::smatch m;
    return std::regex_search(r.out, m, line) ? m[1].str() : "(absent)";
  }
  fs::path dir_;
};

std::string record_time(const fs::path& out, const std::string& stage) {
  return nlohmann::json::parse(slurp(out / ".workflow" / (stage + ".json"))).at("finished_utc");
}

// Every dataset under `group` (recursively), as in tests/fracsim/unit_determinism.cpp.
void datasets(const common::H5Reader& h, const std::string& group, std::vector<std::string>& out) {
  for (const std::string& name : h.list(group)) {
    const std::string path = group == "/" ? "/" + name : group + "/" + name;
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

// fracsim is bit-deterministic for the same scene and seed (also with flow), the mapper and
// assim are deterministic, and the OpenFOAM solver then gets identical input. So "the same
// files" means identical: the same datasets, shapes and values (measured: all 66 datasets of
// result.h5, every one of grid.h5, mask/grid.h5 and the 113 of assim.h5 bit for bit, the
// OpenFOAM case, the Eclipse deck and the solver's CSV files byte for byte).
constexpr double kRel = 0;

// Largest |a - b| relative to the largest |a| of the field (0 when both are all zero).
double field_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double diff = 0, scale = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    diff = std::max(diff, std::abs(a[i] - b[i]));
    scale = std::max(scale, std::abs(a[i]));
  }
  return scale > 0 ? diff / scale : diff;
}

// Compares every dataset of two HDF5 files; returns how many were compared.
std::size_t expect_same_datasets(const fs::path& a, const fs::path& b) {
  const common::H5Reader ha(a.string()), hb(b.string());
  std::vector<std::string> la, lb;
  datasets(ha, "/", la);
  datasets(hb, "/", lb);
  EXPECT_EQ(la, lb) << a << " and " << b << " hold different datasets";
  std::size_t compared = 0;
  for (const std::string& path : la) {
    if (!hb.exists(path)) continue;
    SCOPED_TRACE(a.filename().string() + ":" + path);
    EXPECT_EQ(ha.shape(path), hb.shape(path));
    std::vector<std::int64_t> ia, ib;
    bool integer = true;
    try {
      ia = ha.read_int(path);
      ib = hb.read_int(path);
    } catch (const common::RunError&) {
      integer = false;
    }
    if (integer) {
      EXPECT_EQ(ia, ib);
    } else {
      const auto da = ha.read_double(path), db = hb.read_double(path);
      EXPECT_EQ(da.size(), db.size());
      EXPECT_LE(field_difference(da, db), kRel);
    }
    ++compared;
  }
  return compared;
}

// Text files (OpenFOAM dictionaries and fields, Eclipse decks) token by token: words
// exactly, each number within `rel` of its own magnitude.
void expect_same_text(const fs::path& a, const fs::path& b, double rel) {
  SCOPED_TRACE(a.string());
  const std::regex number(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
  auto split = [&](const std::string& text, std::string& words, std::vector<double>& nums) {
    for (std::sregex_iterator it(text.begin(), text.end(), number), end; it != end; ++it)
      nums.push_back(std::stod(it->str()));
    words = std::regex_replace(text, number, "#");
  };
  std::string wa, wb;
  std::vector<double> na, nb;
  split(slurp(a), wa, na);
  split(slurp(b), wb, nb);
  ASSERT_FALSE(wa.empty()) << "empty file";
  EXPECT_EQ(wa, wb) << "the files differ in more than numbers";
  ASSERT_EQ(na.size(), nb.size());
  std::size_t worst = 0;
  double worst_rel = 0;
  for (std::size_t i = 0; i < na.size(); ++i) {
    const double d = std::abs(na[i] - nb[i]);
    const double r = d == 0 ? 0 : d / std::max(std::abs(na[i]), std::abs(nb[i]));
    if (r > worst_rel) worst_rel = r, worst = i;
  }
  EXPECT_LE(worst_rel, rel) << "number " << worst << ": " << na[worst] << " vs " << nb[worst];
}

// A CSV file with a header, column by column: |a - b| <= rel max(|a|, |b|) + abs.
struct Tolerance {
  double rel = 0, abs = 0;
};
void expect_same_csv(const fs::path& a, const fs::path& b,
                     const std::map<std::string, Tolerance>& tolerances) {
  SCOPED_TRACE(a.string());
  auto rows = [](const fs::path& p) {
    std::vector<std::vector<std::string>> out;
    std::istringstream in(slurp(p));
    std::string line;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::istringstream ls(line);
      std::string c;
      while (std::getline(ls, c, ',')) cells.push_back(c);
      out.push_back(cells);
    }
    return out;
  };
  const auto ra = rows(a), rb = rows(b);
  ASSERT_GE(ra.size(), 2u) << "no data rows";
  ASSERT_EQ(ra.size(), rb.size());
  EXPECT_EQ(ra[0], rb[0]) << "headers differ";
  for (std::size_t i = 1; i < ra.size(); ++i) {
    ASSERT_EQ(ra[i].size(), ra[0].size());
    ASSERT_EQ(rb[i].size(), ra[0].size());
    for (std::size_t j = 0; j < ra[0].size(); ++j) {
      const auto t = tolerances.find(ra[0][j]);
      if (t == tolerances.end()) {
        EXPECT_EQ(ra[i][j], rb[i][j]) << "row " << i << ", column " << ra[0][j];
        continue;
      }
      const double x = std::stod(ra[i][j]), y = std::stod(rb[i][j]);
      EXPECT_LE(std::abs(x - y), t->second.rel * std::max(std::abs(x), std::abs(y)) + t->second.abs)
          << "row " << i << ", column " << ra[0][j] << ": " << x << " vs " << y;
    }
  }
}

// JSON values: the same structure, strings and integers exactly, reals within kRel.
void expect_same_json(const nlohmann::json& a, const nlohmann::json& b, const std::string& key) {
  SCOPED_TRACE(key);
  if (a.is_number_float() || b.is_number_float()) {
    ASSERT_TRUE(a.is_number() && b.is_number()) << a << " vs " << b;
    const double x = a.get<double>(), y = b.get<double>();
    EXPECT_LE(std::abs(x - y), kRel * std::max(std::abs(x), 1e-300)) << x << " vs " << y;
  } else if (a.is_array() && b.is_array()) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) expect_same_json(a[i], b[i], key);
  } else if (a.is_object() && b.is_object()) {
    ASSERT_EQ(a.size(), b.size()) << a << " vs " << b;
    for (const auto& [k, v] : a.items()) {
      ASSERT_TRUE(b.contains(k)) << k;
      expect_same_json(v, b[k], key + "." + k);
    }
  } else {
    EXPECT_EQ(a, b);
  }
}

TEST_F(Workflow, QuickstartRunsThenSkipsEveryStageThenForceRerunsAll) {
  const fs::path out = dir_ / "out";
  const std::string file = (kSrc / "workflows" / "quickstart.yaml").string();
  const Result first = workflow({"run", file, "--out", out.string()});
  ASSERT_EQ(first.status, 0) << first.out << first.err;
  for (const char* s : kQuickstartStages) EXPECT_EQ(outcome(first, s), "ran") << s;
  EXPECT_TRUE(fs::exists(out / "frac" / "result.h5"));
  EXPECT_TRUE(fs::exists(out / "map" / "grid.h5"));
  EXPECT_TRUE(fs::exists(out / "map" / "openfoam" / "system" / "controlDict"));
  const fs::path wells = out / "darcy" / "case" / "postProcessing" / "wells.csv";
  ASSERT_TRUE(fs::exists(wells));
  // The Darcy run produced: six 30-day steps of the producer at its 1000 psi BHP.
  const std::string csv = slurp(wells);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7) << csv;
  EXPECT_NE(csv.find("PROD,bhp"), std::string::npos) << csv;
  // The EnKF ran its two hypotheses on the fracture mask and ranked them.
  const auto enkf = nlohmann::json::parse(slurp(out / "enkf" / "summary.json"));
  EXPECT_EQ(enkf.at("members"), 20);
  EXPECT_EQ(enkf.at("cycles"), 12);
  EXPECT_EQ(enkf.at("hypotheses").size(), 2u);
  EXPECT_TRUE(enkf.at("best_hypothesis") == "mapped" || enkf.at("best_hypothesis") == "none");
  EXPECT_TRUE(fs::exists(out / "enkf" / "assim.h5"));
  for (const char* s : kQuickstartStages) {
    EXPECT_TRUE(fs::exists(out / "logs" / (std::string(s) + ".log"))) << s;
    EXPECT_TRUE(fs::exists(out / ".workflow" / (std::string(s) + ".json"))) << s;
  }
  // Nothing left in the runner's work area, and where things are is printed.
  EXPECT_TRUE(fs::is_empty(out / ".workflow" / "tmp"));
  EXPECT_NE(first.out.find((out / "darcy").string()), std::string::npos) << first.out;
  EXPECT_NE(first.out.find("figures:\n"), std::string::npos) << first.out;
  for (const char* f : kQuickstartFigures) {
    EXPECT_TRUE(is_png(out / f)) << f;
    EXPECT_NE(first.out.find("  " + (out / f).string() + "\n"), std::string::npos)
        << f << " not listed\n"
        << first.out;
  }
  EXPECT_NE(first.out.find("logs: " + (out / "logs").string()), std::string::npos) << first.out;

  const auto mtime = fs::last_write_time(out / "frac" / "result.h5");
  const std::string t_map = record_time(out, "map");
  ::sleep(1);  // record times have a resolution of one second
  const Result second = workflow({"run", file, "--out", out.string()});
  ASSERT_EQ(second.status, 0) << second.out << second.err;
  for (const char* s : kQuickstartStages)
    EXPECT_EQ(outcome(second, s), "skipped (up to date)") << s << "\n" << second.out;
  EXPECT_EQ(fs::last_write_time(out / "frac" / "result.h5"), mtime);
  EXPECT_EQ(record_time(out, "map"), t_map);

  const Result forced = workflow({"run", file, "--out", out.string(), "--force"});
  ASSERT_EQ(forced.status, 0) << forced.out << forced.err;
  for (const char* s : kQuickstartStages) EXPECT_EQ(outcome(forced, s), "ran") << s;
  EXPECT_NE(record_time(out, "map"), t_map);
}

TEST_F(Workflow, ChangingOneInputRerunsOnlyWhatDependsOnIt) {
  // Own copies of the scene and the map file, so they can be edited.
  fs::copy_file(kSrc / "cases" / "injection_small.yaml", dir_ / "scene.yaml");
  fs::copy_file(kSrc / "cases" / "mapper" / "quickstart_map.yaml", dir_ / "map.yaml");
  const fs::path file = write("wf.yaml",
                              "out: out\n"
                              "stages:\n"
                              "  frac: {kind: fracsim, config: scene.yaml, args: [--quiet]}\n"
                              "  map:\n"
                              "    kind: mapper\n"
                              "    config: map.yaml\n"
                              "    set: {fractures.file: \"${stages.frac.out}/result.h5\"}\n"
                              "    inputs: [\"${stages.frac.out}/result.h5\"]\n"
                              "  darcy:\n"
                              "    kind: command\n"
                              "    inputs: [\"${stages.map.out}/openfoam\"]\n"
                              "    env: {WM_PROJECT_DIR: /usr/share/openfoam}\n"
                              "    run:\n"
                              "      - [cp, -r, \"${stages.map.out}/openfoam\", \"${out}/case\"]\n"
                              "      - [\"${bin.fracpipeDarcyFoam}\", -case, \"${out}/case\"]\n"
                              "    outputs: [case/postProcessing/wells.csv]\n"
                              "  other:\n"
                              "    kind: command\n"
                              "    inputs: [scene.yaml]\n"
                              "    run: [cp, scene.yaml, \"${out}/copy.yaml\"]\n");
  const Result first = workflow({"run", file.string()});
  ASSERT_EQ(first.status, 0) << first.out << first.err;
  for (const char* s : {"frac", "map", "darcy", "other"}) EXPECT_EQ(outcome(first, s), "ran") << s;
  ASSERT_TRUE(fs::exists(dir_ / "out" / "other" / "copy.yaml"));

  // Touching without changing the content reruns nothing: hashes, not times.
  fs::last_write_time(dir_ / "scene.yaml", fs::file_time_type::clock::now());
  fs::last_write_time(dir_ / "map.yaml", fs::file_time_type::clock::now());
  const Result touched = workflow({"run", file.string()});
  ASSERT_EQ(touched.status, 0) << touched.out << touched.err;
  for (const char* s : {"frac", "map", "darcy", "other"})
    EXPECT_EQ(outcome(touched, s), "skipped (up to date)") << s << "\n" << touched.out;

  // A change of the map file reruns the mapper and the Darcy run after it, not fracsim
  // and not the stage that only reads the scene.
  std::string map = slurp(dir_ / "map.yaml");
  const auto at = map.find("schedule: {steps: 6, step: 30 d}");
  ASSERT_NE(at, std::string::npos) << "cases/mapper/quickstart_map.yaml changed; adapt this test";
  map.replace(at, 32, "schedule: {steps: 4, step: 30 d}");
  write("map.yaml", map);
  const Result changed = workflow({"run", file.string()});
  ASSERT_EQ(changed.status, 0) << changed.out << changed.err;
  EXPECT_EQ(outcome(changed, "frac"), "skipped (up to date)") << changed.out;
  EXPECT_EQ(outcome(changed, "other"), "skipped (up to date)") << changed.out;
  EXPECT_EQ(outcome(changed, "map"), "ran") << changed.out;
  EXPECT_EQ(outcome(changed, "darcy"), "ran") << changed.out;
  EXPECT_NE(
      changed.err.find("map: running mapper (input " + (dir_ / "map.yaml").string() + " changed)"),
      std::string::npos)
      << changed.err;
  const std::string csv = slurp(dir_ / "out" / "darcy" / "case" / "postProcessing" / "wells.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 5) << "4 steps + header:\n" << csv;

  // Editing a stage's output by hand makes it stale too.
  std::ofstream(dir_ / "out" / "other" / "copy.yaml", std::ios::app) << "# edited\n";
  const Result edited = workflow({"run", file.string()});
  ASSERT_EQ(edited.status, 0) << edited.out << edited.err;
  EXPECT_EQ(outcome(edited, "other"), "ran") << edited.out;
  EXPECT_EQ(outcome(edited, "frac"), "skipped (up to date)") << edited.out;
}

TEST_F(Workflow, FailingStageReportsItsLogAndStopsTheStagesAfterIt) {
  const fs::path file =
      write("wf.yaml",
            "stages:\n"
            "  good: {kind: command, run: [cp, wf.yaml, \"${out}/wf.yaml\"]}\n"
            "  bad:\n"
            "    kind: command\n"
            "    run:\n"
            "      - [sh, -c, \"echo half > $0/half.txt; echo line one; echo oops >&2; exit 3\", "
            "\"${out}\"]\n"
            "    outputs: [half.txt]\n"
            "  after_bad: {kind: command, inputs: [\"${stages.bad.out}/half.txt\"], run: [true]}\n"
            "  after_that: {kind: command, after: [after_bad], run: [true]}\n"
            "  map:\n"
            "    kind: mapper\n"
            "    config: " +
                (kSrc / "cases" / "mapper" / "quickstart_map.yaml").string() +
                "\n"
                "    set: {fractures.file: /nonexistent/result.h5}\n"
                "  after_map: {kind: command, after: [map], run: [true]}\n"
                "  independent: {kind: command, run: [true]}\n");
  const Result r = workflow({"run", file.string(), "--out", (dir_ / "out").string()});
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_EQ(outcome(r, "good"), "ran") << r.out;
  EXPECT_EQ(outcome(r, "bad"), "FAILED") << r.out;
  EXPECT_EQ(outcome(r, "after_bad"), "not run") << r.out;
  EXPECT_EQ(outcome(r, "after_that"), "not run") << r.out;
  EXPECT_EQ(outcome(r, "map"), "FAILED") << r.out;
  EXPECT_EQ(outcome(r, "after_map"), "not run") << r.out;
  EXPECT_EQ(outcome(r, "independent"), "ran") << r.out;
  // The message names the stage, the program's exit status and the log, and shows the
  // log's last lines.
  const std::string log = (dir_ / "out" / "logs" / "bad.log").string();
  EXPECT_NE(r.err.find("stage 'bad' failed: sh exited with status 3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("log: " + log), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("    oops"), std::string::npos) << r.err;
  EXPECT_NE(slurp(log).find("line one"), std::string::npos);
  EXPECT_NE(r.err.find("stage 'map' failed: mapper exited with status 2"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("/nonexistent/result.h5"), std::string::npos) << "mapper's own message\n"
                                                                     << r.err;
  // Nothing half-written looks complete: no folder, no record of the failed stages.
  EXPECT_FALSE(fs::exists(dir_ / "out" / "bad"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "map"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / ".workflow" / "bad.json"));
  EXPECT_FALSE(fs::exists(dir_ / "out" / "after_bad"));
  EXPECT_TRUE(fs::is_empty(dir_ / "out" / ".workflow" / "tmp"));
  EXPECT_TRUE(fs::exists(dir_ / "out" / "good" / "wf.yaml"));

  // A stage that exits 0 without its declared output fails as well.
  const fs::path f2 = write("wf2.yaml",
                            "stages:\n"
                            "  lazy: {kind: command, run: [true], outputs: [result.txt]}\n");
  const Result r2 = workflow({"run", f2.string(), "--out", (dir_ / "out2").string()});
  EXPECT_EQ(r2.status, 1);
  EXPECT_NE(r2.err.find("stage 'lazy' failed: declared output result.txt was not written"),
            std::string::npos)
      << r2.err;
  EXPECT_FALSE(fs::exists(dir_ / "out2" / "lazy"));
}

TEST_F(Workflow, OnlyRunsTheStageAndWhatItDependsOn) {
  const fs::path file = write("wf.yaml",
                              "stages:\n"
                              "  a: {kind: command, run: [cp, wf.yaml, \"${out}/a.txt\"]}\n"
                              "  b:\n"
                              "    kind: command\n"
                              "    run: [cp, \"${stages.a.out}/a.txt\", \"${out}/b.txt\"]\n"
                              "  c: {kind: command, after: [b], run: [\"true\"]}\n"
                              "  d: {kind: command, run: [\"true\"]}\n");
  const std::string out = (dir_ / "out").string();
  const Result r = workflow({"run", file.string(), "--out", out, "--only", "b"});
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_EQ(outcome(r, "a"), "ran") << r.out;
  EXPECT_EQ(outcome(r, "b"), "ran") << r.out;
  EXPECT_EQ(outcome(r, "c"), "(absent)") << r.out;
  EXPECT_EQ(outcome(r, "d"), "(absent)") << r.out;
  EXPECT_EQ(slurp(dir_ / "out" / "b" / "b.txt"), slurp(file));
  const Result all = workflow({"run", file.string(), "--out", out});
  ASSERT_EQ(all.status, 0) << all.out << all.err;
  EXPECT_EQ(outcome(all, "a"), "skipped (up to date)") << all.out;
  EXPECT_EQ(outcome(all, "b"), "skipped (up to date)") << all.out;
  EXPECT_EQ(outcome(all, "c"), "ran") << all.out;
  EXPECT_EQ(outcome(all, "d"), "ran") << all.out;
  const Result bad = workflow({"run", file.string(), "--out", out, "--only", "bb"});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("wf.yaml: --only: unknown stage 'bb'"), std::string::npos) << bad.err;
}

TEST_F(Workflow, CyclesAndUnknownReferencesAreLocated) {
  const fs::path cyc = write("cycle.yaml",
                             "stages:\n"
                             "  a:\n"
                             "    kind: command\n"
                             "    inputs: [\"${stages.b.out}/x\"]\n"
                             "    run: [true]\n"
                             "  b:\n"
                             "    kind: command\n"
                             "    run: [cp, \"${stages.a.out}/y\", \"${out}/x\"]\n");
  for (const char* cmd : {"check", "run"}) {
    const Result r = workflow({cmd, cyc.string(), "--out", (dir_ / "out").string()});
    EXPECT_EQ(r.status, 2) << cmd;
    EXPECT_NE(r.err.find(cyc.string() + ":4: stages.a.inputs[0]: dependency cycle: a -> b -> a"),
              std::string::npos)
        << cmd << ": " << r.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "an invalid workflow writes nothing";

  const fs::path unk = write("unknown.yaml",
                             "stages:\n"
                             "  frac: {kind: command, run: [true]}\n"
                             "  map:\n"
                             "    kind: command\n"
                             "    run:\n"
                             "      - [cp, \"${stages.fracs.out}/result.h5\", \"${out}\"]\n");
  const Result r = workflow({"run", unk.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(unk.string() +
                       ":6: stages.map.run[0][1]: ${stages.fracs.out}: unknown stage 'fracs' "
                       "(did you mean 'frac'?)"),
            std::string::npos)
      << r.err;
  const Result check = workflow({"check", (kSrc / "workflows" / "quickstart.yaml").string()});
  EXPECT_EQ(check.status, 0) << check.err;
  EXPECT_NE(check.out.find("  darcy (command), after map"), std::string::npos) << check.out;
}

TEST_F(Workflow, MakefileGivesTheSameFilesAsTheWorkflow) {
  const Result w = workflow(
      {"run", (kSrc / "workflows" / "quickstart.yaml").string(), "--out", (dir_ / "wf").string()});
  ASSERT_EQ(w.status, 0) << w.out << w.err;
  const int m = run_process({"/usr/bin/make", "-f", (kSrc / "workflows" / "Makefile").string(),
                             "OUT=" + (dir_ / "make").string(), "BUILD=" + kBin.string()},
                            dir_ / "make.log", dir_ / "make.log");
  ASSERT_EQ(m, 0) << slurp(dir_ / "make.log");
  const fs::path a = dir_ / "wf", b = dir_ / "make";
  // Fractures and mapped grid: every dataset (see kRel).
  EXPECT_GE(expect_same_datasets(a / "frac" / "result.h5", b / "frac" / "result.h5"), 20u);
  EXPECT_GE(expect_same_datasets(a / "map" / "grid.h5", b / "map" / "grid.h5"), 5u);
  EXPECT_GE(expect_same_datasets(a / "mask" / "grid.h5", b / "mask" / "grid.h5"), 5u);
  EXPECT_GE(expect_same_datasets(a / "enkf" / "assim.h5", b / "enkf" / "assim.h5"), 5u);
  // summary.json records paths and times: compare the fields that describe the results.
  const auto sa = nlohmann::json::parse(slurp(a / "frac" / "summary.json"));
  const auto sb = nlohmann::json::parse(slurp(b / "frac" / "summary.json"));
  for (const char* k : {"particles", "bonds", "broken_bonds", "events", "fractures", "seed",
                        "scene_sha256", "effects", "elastic", "wellbores", "flow_steps"}) {
    EXPECT_TRUE(sa.contains(k)) << "frac summary.json has no " << k;
    expect_same_json(sa.value(k, nlohmann::json()), sb.value(k, nlohmann::json()),
                     std::string("frac.") + k);
  }
  const auto ma = nlohmann::json::parse(slurp(a / "map" / "summary.json"));
  const auto mb = nlohmann::json::parse(slurp(b / "map" / "summary.json"));
  for (const char* k :
       {"cells", "fracture_cells", "fracture_transmissibility_error", "fracture_pore_volume_m3"}) {
    EXPECT_TRUE(ma.contains(k)) << "map summary.json has no " << k;
    expect_same_json(ma.value(k, nlohmann::json()), mb.value(k, nlohmann::json()),
                     std::string("map.") + k);
  }
  const auto ea = nlohmann::json::parse(slurp(a / "enkf" / "summary.json"));
  const auto eb = nlohmann::json::parse(slurp(b / "enkf" / "summary.json"));
  for (const char* k : {"members", "cycles", "failed_members", "data_rms_initial", "data_rms_final",
                        "hypotheses", "best_hypothesis"}) {
    EXPECT_TRUE(ea.contains(k)) << "enkf summary.json has no " << k;
    expect_same_json(ea.value(k, nlohmann::json()), eb.value(k, nlohmann::json()),
                     std::string("enkf.") + k);
  }
  // The OpenFOAM case and the Eclipse deck the mapper wrote.
  for (const char* f : {"0/K", "0/p", "0/porosity", "constant/wells", "constant/polyMesh/owner",
                        "constant/polyMesh/points", "system/controlDict", "system/fvSolution"})
    expect_same_text(a / "map" / "openfoam" / f, b / "map" / "openfoam" / f, kRel);
  expect_same_text(a / "map" / "eclipse" / "QUICKSTART.DATA",
                   b / "map" / "eclipse" / "QUICKSTART.DATA", kRel);
  // The Darcy run's results, every cell as text (no tolerance).
  const fs::path pa = a / "darcy" / "case" / "postProcessing",
                 pb = b / "darcy" / "case" / "postProcessing";
  expect_same_csv(pa / "wells.csv", pb / "wells.csv", {});
  expect_same_csv(pa / "balance.csv", pb / "balance.csv", {});
  // The Makefile draws the same figures.
  for (const char* f : kQuickstartFigures) EXPECT_TRUE(is_png(b / f)) << f;
}

}  // namespace
