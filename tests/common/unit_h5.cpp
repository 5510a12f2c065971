#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "common/h5.hpp"
#include "test_util.hpp"

using common::H5Reader;
using common::H5Writer;

namespace {

std::string write_sample(const std::string& dir) {
  const std::string path = dir + "/sample.h5";
  H5Writer w(path);
  w.write("/x", std::vector<double>{1.5, -2.25, 3e-300});
  w.write("mesh/nodes", std::vector<double>{0, 0, 1, 0, 1, 1}, 2);
  w.write("/mesh/elements", std::vector<std::int64_t>{0, 1, 2, 1, 2, 3}, 3);
  w.write("/mesh/deep/ids", std::vector<std::int32_t>{7, -8});
  w.write("/empty", std::vector<double>{});
  w.write("/empty_int", std::vector<std::int64_t>{});
  w.attribute("/", "version", std::string("0.1.0+abc"));
  w.attribute("/", "time", 12.5);
  w.attribute("/", "seed", std::int64_t{-42});
  w.attribute("/mesh", "units", std::string("m"));
  w.attribute("/x", "description", std::string("a dataset attribute"));
  w.attribute("/results/step_0001", "t", 0.25);  // group created on demand
  w.close();
  return path;
}

}  // namespace

TEST(H5, RoundTrip) {
  const std::string path = write_sample(common_test::scratch_dir());
  H5Reader r(path);
  EXPECT_EQ(r.read_double("/x"), (std::vector<double>{1.5, -2.25, 3e-300}));
  EXPECT_EQ(r.read_double("/mesh/nodes"), (std::vector<double>{0, 0, 1, 0, 1, 1}));
  EXPECT_EQ(r.shape("/mesh/nodes"), (std::vector<std::size_t>{3, 2}));
  EXPECT_EQ(r.read_int("/mesh/elements"), (std::vector<std::int64_t>{0, 1, 2, 1, 2, 3}));
  EXPECT_EQ(r.shape("/mesh/elements"), (std::vector<std::size_t>{2, 3}));
  EXPECT_EQ(r.read_int("/mesh/deep/ids"), (std::vector<std::int64_t>{7, -8}));
  EXPECT_EQ(r.shape("/x"), (std::vector<std::size_t>{3}));
  EXPECT_EQ(r.read_string_attribute("/", "version"), "0.1.0+abc");
  EXPECT_EQ(r.read_double_attribute("/", "time"), 12.5);
  EXPECT_EQ(r.read_int_attribute("/", "seed"), -42);
  EXPECT_EQ(r.read_string_attribute("/mesh", "units"), "m");
  EXPECT_EQ(r.read_string_attribute("/x", "description"), "a dataset attribute");
  EXPECT_EQ(r.read_double_attribute("/results/step_0001", "t"), 0.25);
  EXPECT_TRUE(r.exists("/mesh/deep/ids"));
  EXPECT_TRUE(r.exists("mesh"));
  EXPECT_FALSE(r.exists("/mesh/nothing/here"));
  EXPECT_EQ(r.list("/"), (std::vector<std::string>{"empty", "empty_int", "mesh", "results", "x"}));
  EXPECT_EQ(r.list("/mesh"), (std::vector<std::string>{"deep", "elements", "nodes"}));
}

TEST(H5, EmptyDataset) {
  const std::string path = write_sample(common_test::scratch_dir());
  H5Reader r(path);
  EXPECT_TRUE(r.read_double("/empty").empty());
  EXPECT_TRUE(r.read_int("/empty_int").empty());
  EXPECT_EQ(r.shape("/empty"), (std::vector<std::size_t>{0}));
}

TEST(H5, OverwriteDatasetAndAttribute) {
  const std::string path = common_test::scratch_dir() + "/o.h5";
  {
    H5Writer w(path);
    w.write("/a", std::vector<double>{1, 2, 3});
    w.write("/a", std::vector<double>{4});
    w.attribute("/a", "n", std::string("first"));
    w.attribute("/a", "n", std::string("second"));
  }  // destructor closes
  H5Reader r(path);
  EXPECT_EQ(r.read_double("/a"), (std::vector<double>{4}));
  EXPECT_EQ(r.read_string_attribute("/a", "n"), "second");
}

TEST(H5, ErrorsNameFileAndObjectWithoutHdf5Noise) {
  const std::string dir = common_test::scratch_dir();
  const std::string path = write_sample(dir);
  testing::internal::CaptureStderr();
  try {
    H5Reader r(dir + "/missing.h5");
    ADD_FAILURE();
  } catch (const common::RunError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/missing.h5"), std::string::npos) << e.what();
  }
  H5Reader r(path);
  try {
    r.read_double("/mesh/nope");
    ADD_FAILURE();
  } catch (const common::RunError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":/mesh/nope"), std::string::npos) << e.what();
  }
  EXPECT_THROW(r.read_string_attribute("/", "nope"), common::RunError);
  EXPECT_THROW(r.read_string_attribute("/", "time"), common::RunError);  // not a string
  EXPECT_THROW(r.read_int("/x"), common::RunError);                      // not integers
  EXPECT_THROW(r.list("/x"), common::RunError);                          // not a group
  EXPECT_THROW(H5Writer(dir + "/no/such/dir/f.h5"), common::RunError);
  {
    H5Writer w(dir + "/bad.h5");
    EXPECT_THROW(w.write("/m", std::vector<double>{1, 2, 3}, 2), common::RunError);
    w.write("/d", std::vector<double>{1});
    EXPECT_THROW(w.write("/d/inside", std::vector<double>{1}), common::RunError);
  }
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");  // HDF5's own printing is off
}

// The files must open in h5py (the analysis scripts use it), strings coming back as str.
TEST(H5, ReadableByH5py) {
  std::string python;
  for (const char* candidate : {"python3", "/usr/bin/python3"}) {
    const std::string probe = std::string(candidate) + " -c 'import h5py' >/dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) {
      python = candidate;
      break;
    }
  }
  if (python.empty()) GTEST_SKIP() << "python3 with h5py not available";
  const std::string path = write_sample(common_test::scratch_dir());
  const std::string script =
      "import h5py, sys\n"
      "f = h5py.File(sys.argv[1], 'r')\n"
      "v = f.attrs['version']\n"
      "assert isinstance(v, str) and v == '0.1.0+abc', repr(v)\n"
      "assert f['mesh'].attrs['units'] == 'm'\n"
      "assert float(f.attrs['time']) == 12.5 and int(f.attrs['seed']) == -42\n"
      "assert f['mesh/nodes'].shape == (3, 2) and f['mesh/nodes'][2, 1] == 1.0\n"
      "assert f['mesh/elements'].dtype == 'int64' and f['mesh/deep/ids'].dtype == 'int32'\n"
      "assert f['empty'].shape == (0,)\n"
      "assert list(f['x'][:]) == [1.5, -2.25, 3e-300]\n";
  const std::string script_path = path + ".py";
  FILE* out = std::fopen(script_path.c_str(), "w");
  ASSERT_NE(out, nullptr);
  std::fputs(script.c_str(), out);
  std::fclose(out);
  const std::string cmd = python + " " + script_path + " " + path;
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}
