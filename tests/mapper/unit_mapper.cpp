// Bad input to the mapper (issue 4): each gives a clear error naming what is wrong.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "common/h5.hpp"
#include "mapper/deck.hpp"
#include "mapper/mapping.hpp"
#include "mapper/run.hpp"

namespace fs = std::filesystem;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("mapper_unit_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_fractures(const std::string& path, std::vector<double> x0, std::vector<double> y0,
                     std::vector<double> x1, std::vector<double> y1, std::vector<double> b) {
  common::H5Writer h(path);
  h.write("/fractures/x0", x0);
  h.write("/fractures/y0", y0);
  h.write("/fractures/x1", x1);
  h.write("/fractures/y1", y1);
  h.write("/fractures/aperture", b);
  h.close();
}

std::string map_yaml(const std::string& frac, const std::string& grid) {
  return "fractures: {file: " + frac + "}\ngrid: " + grid + "\n";
}

// Runs the whole job from a map text; returns the InputError's message ("" when none).
std::string run_error(const fs::path& dir, const std::string& yaml) {
  const fs::path map = dir / "map.yaml";
  std::ofstream(map) << yaml;
  try {
    const auto job = mapper::load_map(map.string());
    mapper::run_to_folder(job, (dir / "out").string());
  } catch (const common::InputError& e) {
    EXPECT_FALSE(fs::exists(dir / "out")) << "nothing may be written on bad input";
    return e.what();
  }
  return "";
}

const char* kGrid = "{nx: 10, ny: 10, extent: [10 m, 10 m]}";

TEST(MapperInput, MissingFractureFile) {
  const auto d = temp_dir("missing");
  const std::string e = run_error(d, map_yaml("nowhere.h5", kGrid));
  EXPECT_NE(e.find("map.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("fractures.file"), std::string::npos) << e;
  EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
}

TEST(MapperInput, FileWithoutFractures) {
  const auto d = temp_dir("nofrac");
  {
    common::H5Writer h((d / "r.h5").string());
    h.write("/particles/x", std::vector<double>{1, 2});
  }
  const std::string e = run_error(d, map_yaml("r.h5", kGrid));
  EXPECT_NE(e.find("no /fractures"), std::string::npos) << e;
  // Not HDF5 at all.
  std::ofstream(d / "t.h5") << "text";
  EXPECT_NE(run_error(d, map_yaml("t.h5", kGrid)).find("not a readable HDF5"), std::string::npos);
}

TEST(MapperInput, ZeroCells) {
  const auto d = temp_dir("zero");
  write_fractures((d / "r.h5").string(), {1}, {1}, {2}, {2}, {1e-4});
  const std::string e = run_error(d, map_yaml("r.h5", "{nx: 0, ny: 10, extent: [10 m, 10 m]}"));
  EXPECT_NE(e.find("map.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("grid.nx"), std::string::npos) << e;
  mapper::GridSpec g;  // library level
  EXPECT_THROW(mapper::matrix_grid(g, {}), common::InputError);
}

TEST(MapperInput, FractureOutsideGrid) {
  const auto d = temp_dir("outside");
  write_fractures((d / "r.h5").string(), {1, 5}, {1, 5}, {2, 12}, {2, 5}, {1e-4, 1e-4});
  const std::string e = run_error(d, map_yaml("r.h5", kGrid));
  EXPECT_NE(e.find("fractures[1]"), std::string::npos) << e;
  EXPECT_NE(e.find("outside the grid"), std::string::npos) << e;
}

TEST(MapperInput, NegativeAperture) {
  const auto d = temp_dir("negative");
  write_fractures((d / "r.h5").string(), {1, 5}, {1, 5}, {2, 6}, {2, 5}, {1e-4, -1e-5});
  const std::string e = run_error(d, map_yaml("r.h5", kGrid));
  EXPECT_NE(e.find("fractures[1]"), std::string::npos) << e;
  EXPECT_NE(e.find("aperture"), std::string::npos) << e;
}

TEST(MapperInput, UnknownKeyIsLocated) {
  const auto d = temp_dir("unknown");
  write_fractures((d / "r.h5").string(), {1}, {1}, {2}, {2}, {1e-4});
  const std::string e = run_error(d, map_yaml("r.h5", kGrid) + "matrix: {permeabilty: 1 mD}\n");
  EXPECT_NE(e.find("map.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("permeability"), std::string::npos) << e;  // the suggestion
}

TEST(MapperInput, GoodRunWritesEverything) {
  const auto d = temp_dir("good");
  write_fractures((d / "r.h5").string(), {1.5, 2.5}, {5.5, 5.5}, {2.5, 8.5}, {5.5, 8.0},
                  {1e-4, 2e-4});
  EXPECT_EQ(run_error(d, map_yaml("r.h5", kGrid) + "output: {eclipse: true}\n"), "");
  for (const char* f : {"grid.h5", "grid.xdmf", "summary.json", "eclipse/CASE.DATA"})
    EXPECT_TRUE(fs::exists(d / "out" / f)) << f;
}

TEST(BlackOil, CorrelationsAreSane) {
  // Standing at 2800 psi, 42.1 API, 245 F, gas gravity 0.7: ~ 700-900 scf/stb, Bo ~ 1.4-1.6.
  const double rs = mapper::standing_rs(2800, 42.1, 0.7, 245);
  EXPECT_GT(rs, 600);
  EXPECT_LT(rs, 1000);
  const double bo = mapper::standing_bo(rs, 42.1, 0.7, 245);
  EXPECT_GT(bo, 1.3);
  EXPECT_LT(bo, 1.7);
  const double mu = mapper::beggs_robinson_viscosity(rs, 42.1, 245);
  EXPECT_GT(mu, 0.1);
  EXPECT_LT(mu, 1.0);
}

}  // namespace

namespace {

// The deck's SUMMARY asks for what the chapter 6 study reads from OPM directly: recovery
// factor FOPT / FOIP(0), FPR, FOPR, WBHP, WOPR.
TEST(EclipseDeck, SummaryHasFoipAndTheStudysVectors) {
  flow::Grid g;
  g.nx = g.ny = 2;
  g.nz = 1;
  g.dx = g.dy = g.dz = 10;
  g.kx.assign(4, 1e-15);
  g.ky = g.kz = g.kx;
  g.porosity.assign(4, 0.1);
  g.fracture.assign(4, 0);
  mapper::WellSpec w;
  w.x = w.y = 5;
  w.bhp = 1000 * 6894.757293168;
  const std::string d = mapper::eclipse_deck(g, {}, w, {}, "t");
  const auto a = d.find("SUMMARY\n"), b = d.find("SCHEDULE\n");
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  const std::string summary = d.substr(a, b - a);
  for (const char* k : {"\nFOIP\n", "\nFOPT\n", "\nFOPR\n", "\nFPR\n", "\nWBHP\n", "\nWOPR\n"})
    EXPECT_NE(summary.find(k), std::string::npos) << k;
  EXPECT_NE(d.find("'BHP' 5* 1000 /"), std::string::npos);  // Table 6.3's 1000 psi, FIELD
}

}  // namespace
