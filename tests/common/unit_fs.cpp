#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "common/fs.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;

namespace {

std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

void put(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

}  // namespace

TEST(OutputDir, CommitMovesFilesAndReplacesOldOnes) {
  const std::string dir = common_test::scratch_dir() + "/out";
  fs::create_directories(dir);
  put(dir + "/summary.json", "old");
  put(dir + "/keep.txt", "from an earlier run");
  {
    common::OutputDir out(dir);
    EXPECT_EQ(out.dir(), dir);
    const std::string p = out.path("summary.json");
    EXPECT_NE(p, dir + "/summary.json");
    EXPECT_NE(p.find("/.partial-"), std::string::npos);
    put(p, "new");
    put(out.path("fields/step_1.h5"), "h5");  // subfolders are created
    // Nothing visible yet; the earlier result is intact until commit.
    EXPECT_EQ(common::read_file(dir + "/summary.json"), "old");
    EXPECT_FALSE(fs::exists(dir + "/fields"));
    out.commit();
  }
  EXPECT_EQ(common::read_file(dir + "/summary.json"), "new");
  EXPECT_EQ(common::read_file(dir + "/fields/step_1.h5"), "h5");
  EXPECT_EQ(common::read_file(dir + "/keep.txt"), "from an earlier run");
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"fields", "keep.txt", "summary.json"}));
}

TEST(OutputDir, AbandonLeavesNothingThatLooksComplete) {
  const std::string dir = common_test::scratch_dir() + "/out";
  try {
    common::OutputDir out(dir);
    put(out.path("summary.json"), "{}");
    put(out.path("result.h5"), "partial");
    throw std::runtime_error("solver failed");
  } catch (const std::runtime_error&) {
  }
  ASSERT_TRUE(fs::is_directory(dir));
  EXPECT_TRUE(entries(dir).empty());  // no partial folder, no files
}

TEST(OutputDir, RemovesStalePartialFoldersOfDeadProcesses) {
  const std::string dir = common_test::scratch_dir() + "/out";
  fs::create_directories(dir + "/.partial-999999999");  // no such pid
  common::OutputDir out(dir);
  EXPECT_FALSE(fs::exists(dir + "/.partial-999999999"));
}

TEST(OutputDir, NotCreatable) {
  const std::string base = common_test::scratch_dir();
  put(base + "/file", "x");
  EXPECT_THROW(common::OutputDir(base + "/file/sub"), common::RunError);
}

TEST(Files, ReadAndWriteAtomic) {
  const std::string dir = common_test::scratch_dir();
  const std::string path = dir + "/a.txt";
  const std::string data = std::string("line 1\n") + '\0' + "binary";
  common::write_file_atomic(path, data);
  EXPECT_EQ(common::read_file(path), data);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  common::write_file_atomic(path, "replaced");
  EXPECT_EQ(common::read_file(path), "replaced");
  try {
    common::read_file(dir + "/missing.txt");
    ADD_FAILURE();
  } catch (const common::RunError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/missing.txt"), std::string::npos);
  }
  EXPECT_THROW(common::read_file(dir), common::RunError);
}

TEST(Files, CacheDirHonoursOverride) {
  const std::string dir = common_test::scratch_dir() + "/cache/x";
  const char* old = std::getenv("FRACPIPE_CACHE");
  const std::string saved = old ? old : "";
  setenv("FRACPIPE_CACHE", dir.c_str(), 1);
  EXPECT_EQ(common::cache_dir(), dir);
  EXPECT_TRUE(fs::is_directory(dir));
  unsetenv("FRACPIPE_CACHE");
  const std::string xdg = common_test::scratch_dir() + "/xdg";
  setenv("XDG_CACHE_HOME", xdg.c_str(), 1);
  EXPECT_EQ(common::cache_dir(), xdg + "/fracpipe");
  unsetenv("XDG_CACHE_HOME");
  if (old) setenv("FRACPIPE_CACHE", saved.c_str(), 1);
}
