// workflow run with the real executables (issue 6): the quickstart workflow runs
// (fracsim -> mapper -> fracpipeDarcyFoam), a second run skips every stage, changing one
// input's content reruns only what depends on it (touching without a change reruns
// nothing), --force reruns all, a failing stage reports its exit status and log and stops
// the stages after it, cycles and unknown references are located errors, and the example
// Makefile gives the same files as the workflow.
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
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

// Compares every dataset of two HDF5 files bit for bit; returns how many were compared.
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
      EXPECT_TRUE(
          da.size() == db.size() &&
          (da.empty() || std::memcmp(da.data(), db.data(), da.size() * sizeof(double)) == 0))
          << "values differ";
    }
    ++compared;
  }
  return compared;
}

TEST_F(Workflow, QuickstartRunsThenSkipsEveryStageThenForceRerunsAll) {
  const fs::path out = dir_ / "out";
  const std::string file = (kSrc / "workflows" / "quickstart.yaml").string();
  const Result first = workflow({"run", file, "--out", out.string()});
  ASSERT_EQ(first.status, 0) << first.out << first.err;
  for (const char* s : {"frac", "map", "darcy"}) EXPECT_EQ(outcome(first, s), "ran") << s;
  EXPECT_TRUE(fs::exists(out / "frac" / "result.h5"));
  EXPECT_TRUE(fs::exists(out / "map" / "grid.h5"));
  EXPECT_TRUE(fs::exists(out / "map" / "openfoam" / "system" / "controlDict"));
  const fs::path wells = out / "darcy" / "case" / "postProcessing" / "wells.csv";
  ASSERT_TRUE(fs::exists(wells));
  // The Darcy run produced: six 30-day steps of the producer at its 1000 psi BHP.
  const std::string csv = slurp(wells);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7) << csv;
  EXPECT_NE(csv.find("PROD,bhp"), std::string::npos) << csv;
  for (const char* s : {"frac", "map", "darcy"}) {
    EXPECT_TRUE(fs::exists(out / "logs" / (std::string(s) + ".log"))) << s;
    EXPECT_TRUE(fs::exists(out / ".workflow" / (std::string(s) + ".json"))) << s;
  }
  // Nothing left in the runner's work area, and where things are is printed.
  EXPECT_TRUE(fs::is_empty(out / ".workflow" / "tmp"));
  EXPECT_NE(first.out.find((out / "darcy").string()), std::string::npos) << first.out;
  EXPECT_NE(first.out.find("figures:"), std::string::npos) << first.out;
  EXPECT_NE(first.out.find("logs: " + (out / "logs").string()), std::string::npos) << first.out;

  const auto mtime = fs::last_write_time(out / "frac" / "result.h5");
  const std::string t_map = record_time(out, "map");
  ::sleep(1);  // record times have a resolution of one second
  const Result second = workflow({"run", file, "--out", out.string()});
  ASSERT_EQ(second.status, 0) << second.out << second.err;
  for (const char* s : {"frac", "map", "darcy"})
    EXPECT_EQ(outcome(second, s), "skipped (up to date)") << s << "\n" << second.out;
  EXPECT_EQ(fs::last_write_time(out / "frac" / "result.h5"), mtime);
  EXPECT_EQ(record_time(out, "map"), t_map);

  const Result forced = workflow({"run", file, "--out", out.string(), "--force"});
  ASSERT_EQ(forced.status, 0) << forced.out << forced.err;
  for (const char* s : {"frac", "map", "darcy"}) EXPECT_EQ(outcome(forced, s), "ran") << s;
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
  // Fractures and mapped grid: every dataset bit for bit.
  EXPECT_GE(expect_same_datasets(a / "frac" / "result.h5", b / "frac" / "result.h5"), 20u);
  EXPECT_GE(expect_same_datasets(a / "map" / "grid.h5", b / "map" / "grid.h5"), 5u);
  // summary.json records paths and times: compare the fields that describe the results.
  const auto sa = nlohmann::json::parse(slurp(a / "frac" / "summary.json"));
  const auto sb = nlohmann::json::parse(slurp(b / "frac" / "summary.json"));
  for (const char* k : {"particles", "bonds", "broken_bonds", "events", "fractures", "seed",
                        "scene_sha256", "mass_balance_relative_error", "wellbores"})
    EXPECT_EQ(sa.value(k, nlohmann::json()), sb.value(k, nlohmann::json())) << "frac " << k;
  const auto ma = nlohmann::json::parse(slurp(a / "map" / "summary.json"));
  const auto mb = nlohmann::json::parse(slurp(b / "map" / "summary.json"));
  for (const char* k :
       {"cells", "fracture_cells", "fracture_transmissibility_error", "fracture_pore_volume_m3"})
    EXPECT_EQ(ma.value(k, nlohmann::json()), mb.value(k, nlohmann::json())) << "map " << k;
  // The OpenFOAM case and the Darcy run's results: byte for byte.
  for (const char* f : {"0/K", "0/p", "0/porosity", "constant/wells", "system/controlDict"})
    EXPECT_EQ(slurp(a / "map" / "openfoam" / f), slurp(b / "map" / "openfoam" / f)) << f;
  EXPECT_EQ(slurp(a / "map" / "eclipse" / "QUICKSTART.DATA"),
            slurp(b / "map" / "eclipse" / "QUICKSTART.DATA"));
  for (const char* f : {"wells.csv", "balance.csv"}) {
    const fs::path pa = a / "darcy" / "case" / "postProcessing" / f;
    ASSERT_TRUE(fs::exists(pa)) << pa;
    EXPECT_EQ(slurp(pa), slurp(b / "darcy" / "case" / "postProcessing" / f)) << f;
  }
}

}  // namespace
