// grid.h5 (INTERFACES.md, mapper output): write/read round trip, layout, bad files.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <string>

#include "common/error.hpp"
#include "common/h5.hpp"
#include "flow/grid.hpp"

using namespace flow;

namespace {

std::string scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(FRACPIPE_BINARY_DIR) / "test-tmp" /
                                    "flow" /
                                    (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

Grid random_grid() {
  Grid g = Grid::uniform(5, 4, 3, 2.5, 3.0, 7.0, 1e-15, 0.1);
  g.origin = {100.0, -20.0, 3000.0};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (long c = 0; c < g.cells(); ++c) {
    g.kx[c] = std::pow(10.0, -20 + 8 * u(rng));
    g.ky[c] = std::pow(10.0, -20 + 8 * u(rng));
    g.kz[c] = std::pow(10.0, -20 + 8 * u(rng));
    g.porosity[c] = 0.01 + 0.3 * u(rng);
    g.fracture[c] = u(rng) < 0.2;
  }
  return g;
}

}  // namespace

TEST(GridH5, RoundTripIsExact) {
  const std::string path = scratch_dir() + "/grid.h5";
  const Grid g = random_grid();
  write_grid_h5(g, path);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const Grid r = read_grid_h5(path);
  EXPECT_EQ(r.nx, g.nx);
  EXPECT_EQ(r.ny, g.ny);
  EXPECT_EQ(r.nz, g.nz);
  EXPECT_EQ(r.dx, g.dx);
  EXPECT_EQ(r.dy, g.dy);
  EXPECT_EQ(r.dz, g.dz);
  EXPECT_EQ(r.origin, g.origin);
  EXPECT_EQ(r.kx, g.kx);
  EXPECT_EQ(r.ky, g.ky);
  EXPECT_EQ(r.kz, g.kz);
  EXPECT_EQ(r.porosity, g.porosity);
  EXPECT_EQ(r.fracture, g.fracture);
}

TEST(GridH5, LayoutIsNzNyNxWithXFastest) {
  const std::string path = scratch_dir() + "/grid.h5";
  const Grid g = random_grid();
  write_grid_h5(g, path);
  const common::H5Reader h(path);
  EXPECT_EQ(h.shape("/kx"), (std::vector<std::size_t>{3, 4, 5}));
  EXPECT_EQ(h.shape("/fracture"), (std::vector<std::size_t>{3, 4, 5}));
  EXPECT_EQ(h.read_int_attribute("/", "nx"), 5);
  EXPECT_EQ(h.read_int_attribute("/", "nz"), 3);
  EXPECT_EQ(h.read_double_attribute("/", "dy"), 3.0);
  EXPECT_EQ(h.read_string_attribute("/", "units"), "SI");
  EXPECT_EQ(h.read_string_attribute("/kx", "units"), "m^2");
  // Element [k][j][i] of the flat row-major array is cell (i, j, k).
  const auto ky = h.read_double("/ky");
  EXPECT_EQ(ky[(2 * 4 + 1) * 5 + 3], g.ky[g.index(3, 1, 2)]);
  const auto c = g.center(g.index(3, 1, 2));
  EXPECT_DOUBLE_EQ(c[0], 100.0 + 3.5 * 2.5);
  EXPECT_DOUBLE_EQ(c[2], 3000.0 + 2.5 * 7.0);
}

TEST(GridH5, FileWithoutFractureMaskReadsAsNoFractures) {
  const std::string path = scratch_dir() + "/grid.h5";
  Grid g = random_grid();
  g.fracture.clear();
  write_grid_h5(g, path);  // writes zeros
  const Grid r = read_grid_h5(path);
  EXPECT_EQ(r.fracture, std::vector<std::int32_t>(g.cells(), 0));
}

TEST(GridH5, BadFilesNameTheDataset) {
  const std::string dir = scratch_dir();
  {
    common::H5Writer w(dir + "/short.h5");  // 1-D kx: wrong shape
    w.write("/kx", std::vector<double>(60, 1e-15));
    w.attribute("/", "nx", std::int64_t{5});
    w.attribute("/", "ny", std::int64_t{4});
    w.attribute("/", "nz", std::int64_t{3});
    w.attribute("/", "dx", 1.0);
    w.attribute("/", "dy", 1.0);
    w.attribute("/", "dz", 1.0);
    w.close();
  }
  try {
    read_grid_h5(dir + "/short.h5");
    FAIL() << "no error";
  } catch (const common::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("short.h5"), std::string::npos) << msg;
    EXPECT_NE(msg.find("origin"), std::string::npos) << msg;  // checked before the fields
  }
  {
    common::H5Writer w(dir + "/zero.h5");
    w.attribute("/", "nx", std::int64_t{0});
    w.close();
  }
  try {
    read_grid_h5(dir + "/zero.h5");
    FAIL() << "no error";
  } catch (const common::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at least one cell"), std::string::npos) << e.what();
  }
  Grid g = random_grid();
  g.kz[7] = -1;
  EXPECT_THROW(write_grid_h5(g, dir + "/neg.h5"), common::InputError);
  EXPECT_FALSE(std::filesystem::exists(dir + "/neg.h5"));
  EXPECT_THROW(read_grid_h5(dir + "/missing.h5"), common::RunError);
}

TEST(GridH5, WrongShapeIsReported) {
  const std::string path = scratch_dir() + "/g.h5";
  write_grid_h5(random_grid(), path);
  {  // replace /porosity by a 1-D dataset of the right length
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    H5Ldelete(f, "porosity", H5P_DEFAULT);
    const hsize_t n = 60;
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t ds =
        H5Dcreate2(f, "porosity", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const std::vector<double> v(60, 0.1);
    H5Dwrite(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Dclose(ds);
    H5Sclose(space);
    H5Fclose(f);
  }
  try {
    read_grid_h5(path);
    FAIL() << "no error";
  } catch (const common::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("g.h5: porosity: expected shape [nz][ny][nx] = 3 x 4 x 5, "
                                         "got 60"),
              std::string::npos)
        << e.what();
  }
}

TEST(GridH5, ArraysMustMatchTheCellCount) {
  Grid g = random_grid();
  g.nx = 4;
  try {
    g.validate();
    FAIL() << "no error";
  } catch (const common::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("grid.kx: expected one value per cell (48)"),
              std::string::npos)
        << e.what();
  }
}
