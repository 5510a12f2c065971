#include "mapper/run.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/fs.hpp"
#include "common/summary.hpp"
#include "common/version.hpp"
#include "flow/openfoam.hpp"

namespace mapper {

using namespace common::dim;

const common::Schema& map_schema() {
  static const common::Schema schema = [] {
    common::Schema s;
    s.section("fractures", "Where the fractures come from.");
    s.string("fractures.file", std::nullopt,
             "fracsim result.h5 with /fractures/* (relative to this file's folder).")
        .required = true;
    s.quantity("fractures.min_aperture", kLength, "0 m",
               "Apertures below this are raised to it (e.g. a residual aperture).")
        .min = 0;
    auto& fp = s.number("fractures.porosity", 0.3, "Porosity of the fracture bulk (Table 6.2).");
    fp.min = 0;
    fp.min_exclusive = true;
    fp.max = 1;
    s.quantity("fractures.height", kLength, "0 m",
               "Fracture height; 0 m: the whole grid height (nz dz).")
        .min = 0;
    s.section("grid", "Cartesian grid of the plan view, optionally extruded in z.");
    for (const char* k : {"grid.nx", "grid.ny"}) {
      auto& c = s.integer(k, std::nullopt, "Cells along x / y.");
      c.required = true;
      c.min = 1;
    }
    s.integer("grid.nz", 1, "Layers of the extrusion (1: a 2D map).").min = 1;
    auto& ext = s.vector("grid.extent", kLength, 2, std::nullopt, "Size along x and y.");
    ext.required = true;
    ext.min = 0;
    ext.min_exclusive = true;
    s.vector("grid.origin", kLength, 2, "[0 m, 0 m]", "Lower-left corner of the grid.");
    auto& dz = s.quantity("grid.dz", kLength, "1 m",
                          "Layer thickness (2D: the out-of-plane thickness of the scene).");
    dz.min = 0;
    dz.min_exclusive = true;
    s.section("matrix", "Matrix properties.");
    s.quantity("matrix.permeability", kPermeability, "100 nD", "kx = ky of the matrix.").min = 0;
    s.number("matrix.kz_ratio", 1.0, "kz / kx of the matrix (Table 6.2: 0.1).").min = 0;
    auto& phi = s.number("matrix.porosity", 0.1, "Matrix porosity.");
    phi.min = 0;
    phi.min_exclusive = true;
    phi.max = 1;
    s.list("matrix.layers", "Layers by y range (later ones win), overriding the matrix.");
    s.quantity("matrix.layers[].y_min", kLength, std::nullopt, "Lower y.").required = true;
    s.quantity("matrix.layers[].y_max", kLength, std::nullopt, "Upper y.").required = true;
    s.quantity("matrix.layers[].permeability", kPermeability, std::nullopt, "kx = ky.").required =
        true;
    auto& lp = s.number("matrix.layers[].porosity", std::nullopt, "Porosity.");
    lp.required = true;
    lp.min = 0;
    lp.min_exclusive = true;
    lp.max = 1;
    s.section("mapping", "How fractures become cells.");
    s.choice("mapping.model", {"zigzag", "planar"}, "zigzag",
             "zigzag: staircase of the real segments; planar: the seed's model 2 equivalent.");
    s.boolean("mapping.path_correction", true,
              "Scale staircase cells by |cos| + |sin| (off only to show the error).");
    s.quantity("mapping.max_permeability", kPermeability, "0 mD",
               "Cap on kx, ky and kz of fracture cells (0: none). Chapter 6 at fracsim's full "
               "resolution needs 1e6 mD: zigzag cells to 8e7 mD beside 0.4 mD stall OPM Flow at "
               "day 29 of 1 460; capped, the recoveries at 10 303 discs move by at most 0.04 "
               "points (docs/mapper.md).")
        .min = 0;
    s.section("output", "What to write besides grid.h5, grid.xdmf and summary.json.");
    s.boolean("output.openfoam", false, "DIR/openfoam: a case for the project's solver.");
    s.boolean("output.eclipse", false, "DIR/eclipse/CASE.DATA for OPM Flow.");
    s.string("output.case_name", "CASE", "Name of the Eclipse deck.");
    s.section("black_oil", "Black-oil inputs of the Eclipse deck (Table 6.3).");
    s.quantity("black_oil.top", kLength, "9000 ft", "Depth of the grid top.");
    s.quantity("black_oil.initial_pressure", kPressure, "5500 psi", "At the top.").min = 0;
    s.quantity("black_oil.bubble_point", kPressure, "2800 psi", "Bubble-point pressure.").min = 0;
    auto& api = s.number("black_oil.api", 42.1, "Oil gravity (API).");
    api.min = 5;
    api.max = 80;
    auto& gg = s.number("black_oil.gas_gravity", 0.7, "Gas gravity (air = 1).");
    gg.min = 0.5;
    gg.max = 1.5;
    s.number("black_oil.temperature_degF", 245, "Reservoir temperature (deg F).").min = 60;
    s.quantity("black_oil.rock_compressibility", kCompressibility, "4e-6 1/psi", "c_R.").min = 0;
    s.quantity("black_oil.rock_reference_pressure", kPressure, "3550 psi",
               "Pressure where c_R is given.");
    auto& sw = s.number("black_oil.water_saturation", 0.16,
                        "Connate = initial water saturation (HC saturation 84%).");
    sw.min = 0;
    sw.max = 0.9;
    s.section("well", "The producer (Eclipse deck and OpenFOAM case).");
    s.string("well.name", "PROD", "Well name.");
    s.vector("well.at", kLength, 2, "[-1 m, -1 m]",
             "Position in the plan; negative: the grid centre.");
    s.quantity("well.bhp", kPressure, "1000 psi", "Flowing bottom-hole pressure (Table 6.3).");
    s.quantity("well.radius", kLength, "0.25 ft", "Wellbore radius.").min = 0;
    s.section("schedule", "Report steps of the deck / time steps of the OpenFOAM case.");
    s.integer("schedule.steps", 12, "Number of steps.").min = 1;
    s.quantity("schedule.step", kTime, "30 d", "Length of each step.").min = 0;
    s.section("fluid", "Single-phase fluid of the OpenFOAM case.");
    s.quantity("fluid.viscosity", kViscosity, "1 cP", "mu.").min = 0;
    s.quantity("fluid.total_compressibility", kCompressibility, "1e-9 1/Pa", "c_t.").min = 0;
    return s;
  }();
  return schema;
}

MapJob load_map(const std::string& path) {
  const common::Config c = common::Config::load_file(path, map_schema());
  MapJob j;
  j.file = path;
  j.text = c.text();
  j.effective = c.effective_yaml();
  const std::filesystem::path f = c.string("fractures.file");
  j.fracture_file =
      f.is_absolute() ? f.string() : (std::filesystem::path(path).parent_path() / f).string();
  j.min_aperture = c.quantity("fractures.min_aperture");
  j.options.fracture_porosity = c.number("fractures.porosity");
  j.options.height = c.quantity("fractures.height");
  j.options.path_correction = c.boolean("mapping.path_correction");
  j.options.max_permeability = c.quantity("mapping.max_permeability");
  j.model = c.string("mapping.model");
  j.grid.nx = static_cast<int>(c.integer("grid.nx"));
  j.grid.ny = static_cast<int>(c.integer("grid.ny"));
  j.grid.nz = static_cast<int>(c.integer("grid.nz"));
  const auto ext = c.vector("grid.extent"), org = c.vector("grid.origin");
  j.grid.dx = ext[0] / j.grid.nx;
  j.grid.dy = ext[1] / j.grid.ny;
  j.grid.dz = c.quantity("grid.dz");
  j.grid.x0 = org[0];
  j.grid.y0 = org[1];
  if (j.options.height > j.grid.nz * j.grid.dz * (1 + 1e-12))
    throw c.error("fractures.height", "is taller than the grid (nz dz)");
  j.matrix.permeability = c.quantity("matrix.permeability");
  j.matrix.kz_ratio = c.number("matrix.kz_ratio");
  j.matrix.porosity = c.number("matrix.porosity");
  for (std::size_t k = 0; k < c.list_size("matrix.layers"); ++k) {
    const std::string p = fmt::format("matrix.layers[{}].", k);
    Layer l{c.quantity(p + "y_min"), c.quantity(p + "y_max"), c.quantity(p + "permeability"),
            c.number(p + "porosity")};
    if (!(l.y_max > l.y_min)) throw c.error(p + "y_max", "must be greater than y_min");
    j.matrix.layers.push_back(l);
  }
  j.openfoam = c.boolean("output.openfoam");
  j.eclipse = c.boolean("output.eclipse");
  j.case_name = c.string("output.case_name");
  if (j.case_name.empty() || j.case_name.find_first_of("/ \\") != std::string::npos)
    throw c.error("output.case_name", "expected a file name without '/' or spaces");
  BlackOil& b = j.black_oil;
  b.top = c.quantity("black_oil.top");
  b.initial_pressure = c.quantity("black_oil.initial_pressure");
  b.bubble_point = c.quantity("black_oil.bubble_point");
  if (b.bubble_point >= b.initial_pressure)
    throw c.error("black_oil.bubble_point",
                  "must be below initial_pressure (the deck starts undersaturated)");
  b.api = c.number("black_oil.api");
  b.gas_gravity = c.number("black_oil.gas_gravity");
  b.temperature_degF = c.number("black_oil.temperature_degF");
  b.rock_compressibility = c.quantity("black_oil.rock_compressibility");
  b.rock_reference_pressure = c.quantity("black_oil.rock_reference_pressure");
  b.water_saturation = c.number("black_oil.water_saturation");
  j.well.name = c.string("well.name");
  const auto at = c.vector("well.at");
  j.well.x = at[0] < 0 ? j.grid.x0 + 0.5 * ext[0] : at[0];
  j.well.y = at[1] < 0 ? j.grid.y0 + 0.5 * ext[1] : at[1];
  if (j.well.x > j.grid.x0 + ext[0] || j.well.y > j.grid.y0 + ext[1] || j.well.x < j.grid.x0 ||
      j.well.y < j.grid.y0)
    throw c.error("well.at", "is outside the grid");
  j.well.bhp = c.quantity("well.bhp");
  j.well.radius = c.quantity("well.radius");
  j.schedule.steps = static_cast<int>(c.integer("schedule.steps"));
  j.schedule.step = c.quantity("schedule.step");
  j.viscosity = c.quantity("fluid.viscosity");
  j.total_compressibility = c.quantity("fluid.total_compressibility");
  if (!(j.viscosity > 0)) throw c.error("fluid.viscosity", "must be > 0");
  if (!(j.total_compressibility > 0)) throw c.error("fluid.total_compressibility", "must be > 0");
  if (!(j.schedule.step > 0)) throw c.error("schedule.step", "must be > 0");
  return j;
}

constexpr double kMilliDarcyM2 = 9.869233e-16;  // 1 mD in m^2, for messages (as deck.cpp)

nlohmann::json run_to_folder(const MapJob& job, const std::string& out_dir) {
  // Everything that can be wrong with the input is found before DIR is touched.
  const FractureSet set = read_fractures(job.fracture_file, job.min_aperture, job.file, 0);
  check_inside(set.segments, job.grid, set.file);
  const std::vector<Segment> segments =
      job.model == "planar" ? planar_equivalent(set.segments, job.grid) : set.segments;
  const MapResult m = map_zigzag(segments, job.grid, job.matrix, job.options);
  m.grid.validate();
  // A wellbore wider than Peaceman's equivalent radius of its cell has no valid index; the
  // fine grids of a mapped plan view often get there. Shrink it to half of r_eq and say so.
  WellSpec well = job.well;
  {
    const int c = m.grid.index(
        std::clamp(static_cast<int>((well.x - job.grid.x0) / job.grid.dx), 0, job.grid.nx - 1),
        std::clamp(static_cast<int>((well.y - job.grid.y0) / job.grid.dy), 0, job.grid.ny - 1), 0);
    const double req =
        flow::peaceman_radius(m.grid.kx[c] > 0 ? m.grid.kx[c] : 1,
                              m.grid.ky[c] > 0 ? m.grid.ky[c] : 1, job.grid.dx, job.grid.dy);
    if (well.radius > 0.5 * req) {
      spdlog::warn(
          "well {}: radius {:.4g} m is not below half of Peaceman's r_eq = {:.4g} m of "
          "its cell; using {:.4g} m",
          well.name, well.radius, req, 0.5 * req);
      well.radius = 0.5 * req;
    }
  }
  spdlog::info(
      "{} model: {} segments -> {} fracture cells of {}; transmissibility error {:.3g}, "
      "pore volume error {:.3g}",
      job.model, segments.size(), m.fracture_cells, m.grid.cells(), m.transmissibility_error,
      m.pore_volume_error);
  if (m.capped_cells > 0)
    spdlog::info(
        "{} fracture cells capped at mapping.max_permeability = {:.4g} mD (largest {:.4g} mD)",
        m.capped_cells, job.options.max_permeability / kMilliDarcyM2,
        m.max_fracture_permeability / kMilliDarcyM2);

  common::OutputDir out(out_dir);
  flow::write_grid_h5(m.grid, out.path("grid.h5"));
  common::write_file_atomic(out.path("grid.xdmf"), grid_xdmf(m.grid));
  nlohmann::json j = common::summary_header(set.seed, set.scene);
  j["map_file"] = job.file;
  j["map_sha256"] = common::sha256_hex(job.text);
  j["fracture_file"] = set.file;
  j["fracsim_version"] = set.version;
  j["model"] = job.model;
  j["cells"] = m.grid.cells();
  j["grid"] = {{"nx", m.grid.nx},   {"ny", m.grid.ny},   {"nz", m.grid.nz},
               {"dx_m", m.grid.dx}, {"dy_m", m.grid.dy}, {"dz_m", m.grid.dz}};
  j["segments_read"] = set.segments.size();
  j["segments_mapped"] = segments.size();
  j["fracture_cells"] = m.fracture_cells;
  j["fracture_transmissibility_error"] = m.transmissibility_error;
  j["fracture_transmissibility_error_max"] = m.transmissibility_error_max;
  j["fracture_pore_volume_m3"] = m.pore_volume;
  j["fracture_pore_volume_error"] = m.pore_volume_error;
  j["well_radius_m"] = well.radius;
  j["path_correction"] = job.options.path_correction;
  j["max_permeability_m2"] = job.options.max_permeability;          // 0: no cap
  j["fracture_permeability_max_m2"] = m.max_fracture_permeability;  // before the cap
  j["capped_cells"] = m.capped_cells;
  j["outputs"] = nlohmann::json::array({"grid.h5", "grid.xdmf", "summary.json"});
  if (job.eclipse) {
    std::filesystem::create_directories(out.path("eclipse"));
    common::write_file_atomic(
        out.path("eclipse/" + job.case_name + ".DATA"),
        eclipse_deck(m.grid, job.black_oil, well, job.schedule, "fracpipe mapper " + job.model));
    j["outputs"].push_back("eclipse/" + job.case_name + ".DATA");
  }
  if (job.openfoam) {
    flow::openfoam::Case c;
    c.grid = m.grid;
    c.fluid.viscosity = job.viscosity;
    c.fluid.total_compressibility = job.total_compressibility;
    c.fluid.reference_pressure = job.black_oil.initial_pressure;
    flow::Well w;
    w.name = job.well.name;
    w.radius = well.radius;
    w.control = flow::WellControl::kBhp;
    w.target = job.well.bhp;
    const int i =
        std::clamp(static_cast<int>((job.well.x - job.grid.x0) / job.grid.dx), 0, job.grid.nx - 1);
    const int jj =
        std::clamp(static_cast<int>((job.well.y - job.grid.y0) / job.grid.dy), 0, job.grid.ny - 1);
    for (int k = 0; k < job.grid.nz; ++k) w.completions.push_back({i, jj, k, 0.0});
    c.wells.push_back(w);
    c.dt = job.schedule.step;
    c.steps = job.schedule.steps;
    flow::openfoam::write_case(out.path("openfoam"), c);
    j["outputs"].push_back("openfoam/");
  }
  j["effective_configuration"] = job.effective;
  common::write_json_atomic(out.path("summary.json"), j);
  out.commit();
  return j;
}

}  // namespace mapper
