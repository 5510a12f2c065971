#include "flow/openfoam.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/error.hpp"
#include "common/fs.hpp"
#include "common/process.hpp"

extern char** environ;

namespace fs = std::filesystem;

namespace flow {

namespace openfoam {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

void bad(const std::string& key, const std::string& what) {
  throw common::InputError({}, key, what);
}

std::string header(const std::string& cls, const std::string& location, const std::string& object) {
  return "FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       " + cls +
         ";\n    location    \"" + location + "\";\n    object      " + object + ";\n}\n\n";
}

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw common::RunError("cannot write " + path.string());
}

// WI (m^3/(Pa s), builtin's definition) of every completion of every well; validates.
std::vector<std::vector<double>> well_indices(const Case& c) {
  const Grid& g = c.grid;
  std::vector<std::vector<double>> wi(c.wells.size());
  std::set<std::string> names;
  for (std::size_t w = 0; w < c.wells.size(); ++w) {
    const Well& well = c.wells[w];
    const std::string key = "wells[" + std::to_string(w) + "]";
    if (well.name.empty() || well.name.find_first_of(" \t\n;{}()\"/") != std::string::npos)
      bad(key + ".name", "a well needs a name without blanks, quotes or ;{}()/");
    if (!names.insert(well.name).second) bad(key + ".name", "duplicate well name " + well.name);
    if (well.completions.empty()) bad(key + ".completions", "needs at least one cell");
    if (!std::isfinite(well.target)) bad(key + ".target", "must be finite");
    std::set<int> cells;
    for (std::size_t q = 0; q < well.completions.size(); ++q) {
      const Completion& cp = well.completions[q];
      const std::string ck = key + ".completions[" + std::to_string(q) + "]";
      if (!g.contains(cp.i, cp.j, cp.k)) bad(ck, "cell outside the grid");
      const int cell = g.index(cp.i, cp.j, cp.k);
      if (!cells.insert(cell).second) bad(ck, "cell completed twice");
      double v = cp.well_index;
      if (!(std::isfinite(v) && v >= 0)) bad(ck + ".well_index", "must be finite and >= 0");
      if (v == 0) {
        try {
          v = peaceman_well_index(g.kx[cell], g.ky[cell], g.dx, g.dy, g.dz, well.radius, well.skin,
                                  c.fluid.viscosity);
        } catch (const std::invalid_argument& e) {
          bad(ck, e.what());
        }
      }
      if (!(v > 0)) bad(ck, "well index is zero");
      wi[w].push_back(v);
    }
  }
  return wi;
}

void write_mesh(const fs::path& dir, const Grid& g) {
  const int nx = g.nx, ny = g.ny, nz = g.nz;
  const long px = nx + 1, py = ny + 1;
  auto pt = [&](long i, long j, long k) { return i + px * (j + py * k); };
  std::string s = header("vectorField", "constant/polyMesh", "points");
  s += std::to_string(px * py * (nz + 1)) + "\n(\n";
  for (long k = 0; k <= nz; ++k)
    for (long j = 0; j <= ny; ++j)
      for (long i = 0; i <= nx; ++i)
        s += "(" + num(g.origin[0] + i * g.dx) + " " + num(g.origin[1] + j * g.dy) + " " +
             num(g.origin[2] + k * g.dz) + ")\n";
  s += ")\n";
  write_text(dir / "points", s);

  // Faces: internal ones in upper-triangular order (owner ascending, then neighbour), then
  // the boundary patches. Point order gives the normal by the right-hand rule: +x for
  // (j,k) (j+1,k) (j+1,k+1) (j,k+1) in the plane x = i, and so on.
  std::vector<std::array<long, 4>> faces;
  std::vector<long> owner, neighbour;
  auto xface = [&](long i, long j, long k) {
    return std::array<long, 4>{pt(i, j, k), pt(i, j + 1, k), pt(i, j + 1, k + 1), pt(i, j, k + 1)};
  };
  auto yface = [&](long i, long j, long k) {
    return std::array<long, 4>{pt(i, j, k), pt(i, j, k + 1), pt(i + 1, j, k + 1), pt(i + 1, j, k)};
  };
  auto zface = [&](long i, long j, long k) {
    return std::array<long, 4>{pt(i, j, k), pt(i + 1, j, k), pt(i + 1, j + 1, k), pt(i, j + 1, k)};
  };
  auto flip = [](std::array<long, 4> f) {
    std::swap(f[1], f[3]);
    return f;
  };
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const long c = g.index(i, j, k);
        if (i + 1 < nx) {
          faces.push_back(xface(i + 1, j, k));
          owner.push_back(c);
          neighbour.push_back(c + 1);
        }
        if (j + 1 < ny) {
          faces.push_back(yface(i, j + 1, k));
          owner.push_back(c);
          neighbour.push_back(c + nx);
        }
        if (k + 1 < nz) {
          faces.push_back(zface(i, j, k + 1));
          owner.push_back(c);
          neighbour.push_back(c + static_cast<long>(nx) * ny);
        }
      }
  struct Patch {
    std::string name;
    std::size_t start, size;
  };
  std::vector<Patch> patches;
  auto patch = [&](const std::string& name, auto&& add) {
    const std::size_t start = faces.size();
    add();
    patches.push_back({name, start, faces.size() - start});
  };
  patch("xmin", [&] {
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        faces.push_back(flip(xface(0, j, k))), owner.push_back(g.index(0, j, k));
  });
  patch("xmax", [&] {
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        faces.push_back(xface(nx, j, k)), owner.push_back(g.index(nx - 1, j, k));
  });
  patch("ymin", [&] {
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i)
        faces.push_back(flip(yface(i, 0, k))), owner.push_back(g.index(i, 0, k));
  });
  patch("ymax", [&] {
    for (int k = 0; k < nz; ++k)
      for (int i = 0; i < nx; ++i)
        faces.push_back(yface(i, ny, k)), owner.push_back(g.index(i, ny - 1, k));
  });
  patch("zmin", [&] {
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        faces.push_back(flip(zface(i, j, 0))), owner.push_back(g.index(i, j, 0));
  });
  patch("zmax", [&] {
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        faces.push_back(zface(i, j, nz)), owner.push_back(g.index(i, j, nz - 1));
  });

  s = header("faceList", "constant/polyMesh", "faces");
  s += std::to_string(faces.size()) + "\n(\n";
  for (const auto& f : faces)
    s += "4(" + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) +
         " " + std::to_string(f[3]) + ")\n";
  s += ")\n";
  write_text(dir / "faces", s);

  // The note OpenFOAM's own mesh writers put in owner and neighbour; cell_count reads it.
  const std::string note = "nPoints:" + std::to_string(px * py * (nz + 1)) +
                           " nCells:" + std::to_string(g.cells()) +
                           " nFaces:" + std::to_string(faces.size()) +
                           " nInternalFaces:" + std::to_string(neighbour.size());
  auto labels = [&](const std::string& object, const std::vector<long>& v) {
    std::string t = header("labelList", "constant/polyMesh", object);
    t.insert(t.find("    location"), "    note        \"" + note + "\";\n");
    t += std::to_string(v.size()) + "\n(\n";
    for (long x : v) t += std::to_string(x) + "\n";
    t += ")\n";
    write_text(dir / object, t);
  };
  labels("owner", owner);
  labels("neighbour", neighbour);

  s = header("polyBoundaryMesh", "constant/polyMesh", "boundary");
  s += std::to_string(patches.size()) + "\n(\n";
  for (const Patch& p : patches)
    s += "    " + p.name + "\n    {\n        type wall;\n        inGroups 1(wall);\n" +
         "        nFaces " + std::to_string(p.size) + ";\n        startFace " +
         std::to_string(p.start) + ";\n    }\n";
  s += ")\n";
  write_text(dir / "boundary", s);
}

std::string scalar_field_text(const std::string& name, const std::string& time,
                              const std::string& dims, const std::vector<double>& v) {
  std::string s = header("volScalarField", time, name);
  s += "dimensions      " + dims + ";\n\ninternalField   nonuniform List<scalar>\n" +
       std::to_string(v.size()) + "\n(\n";
  for (double x : v) s += num(x) + "\n";
  s += ")\n;\n\nboundaryField\n{\n    \".*\"\n    {\n        type zeroGradient;\n    }\n}\n";
  return s;
}

std::string permeability_text(const std::string& time, const std::vector<double>& kx,
                              const std::vector<double>& ky, const std::vector<double>& kz) {
  std::string s = header("volVectorField", time, "K");
  s += "dimensions      [0 2 0 0 0 0 0];\n\ninternalField   nonuniform List<vector>\n" +
       std::to_string(kx.size()) + "\n(\n";
  for (std::size_t c = 0; c < kx.size(); ++c)
    s += "(" + num(kx[c]) + " " + num(ky[c]) + " " + num(kz[c]) + ")\n";
  s += ")\n;\n\nboundaryField\n{\n    \".*\"\n    {\n        type zeroGradient;\n    }\n}\n";
  return s;
}

const char kPressureDims[] = "[1 -1 -2 0 0 0 0]";

// "key value;" of a dictionary file written by write_control_dict.
double dict_value(const fs::path& path, const std::string& key) {
  std::istringstream in(common::read_file(path.string()));
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string k;
    double v;
    if (ls >> k && k == key && ls >> v) return v;
  }
  throw common::RunError(path.string() + ": no entry " + key);
}

void write_control_dict(const fs::path& dir, double dt, double end_time, int write_interval) {
  std::string s = header("dictionary", "system", "controlDict");
  s += "application     fracpipeDarcyFoam;\nstartFrom       latestTime;\nstartTime       0;\n"
       "stopAt          endTime;\nendTime         " +
       num(end_time) + ";\ndeltaT          " + num(dt) +
       ";\nwriteControl    timeStep;\nwriteInterval   " + std::to_string(write_interval) +
       ";\npurgeWrite      0;\nwriteFormat     ascii;\nwritePrecision  17;\n"
       "writeCompression off;\ntimeFormat      general;\ntimePrecision   15;\n"
       "runTimeModifiable false;\n";
  write_text(dir / "system" / "controlDict", s);
}

// Next free log name: log.NAME, then log.NAME.1, ...
std::string log_name(const fs::path& dir, const std::string& app) {
  fs::path p = dir / ("log." + app);
  for (int n = 1; fs::exists(p); ++n) p = dir / ("log." + app + "." + std::to_string(n));
  return p.string();
}

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

// Values of the internalField of an OpenFOAM ascii field file: `uniform X` (expanded to
// `n` values), `uniform (x y z)` or `nonuniform List<T> N ( ... )` with scalars or vectors.
std::vector<double> parse_internal_field(const std::string& path, std::size_t components,
                                         std::size_t n) {
  const std::string text = common::read_file(path);
  auto fail = [&](const std::string& what) -> std::vector<double> {
    throw common::RunError(path + ": " + what);
  };
  std::size_t pos = text.find("internalField");
  if (pos == std::string::npos) return fail("no internalField");
  pos += std::strlen("internalField");
  const char* p = text.c_str() + pos;
  while (*p == ' ' || *p == '\t' || *p == '\n') ++p;
  std::vector<double> out;
  auto read_numbers = [&](const char*& q, std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) {
      while (*q == ' ' || *q == '\n' || *q == '\t' || *q == '(' || *q == ')') ++q;
      char* end = nullptr;
      const double v = std::strtod(q, &end);
      if (end == q) fail("bad number in internalField");
      out.push_back(v);
      q = end;
    }
  };
  if (std::strncmp(p, "uniform", 7) == 0) {
    p += 7;
    read_numbers(p, components);
    std::vector<double> one = out;
    out.clear();
    for (std::size_t c = 0; c < n; ++c) out.insert(out.end(), one.begin(), one.end());
    return out;
  }
  if (std::strncmp(p, "nonuniform", 10) != 0) return fail("internalField is not (non)uniform");
  p += 10;
  while (*p == ' ') ++p;
  while (*p && *p != ' ' && *p != '\n') ++p;  // List<scalar>
  char* end = nullptr;
  const long count = std::strtol(p, &end, 10);
  if (end == p || count < 0) return fail("no list size in internalField");
  if (n && static_cast<std::size_t>(count) != n)
    return fail("internalField has " + std::to_string(count) + " values, expected " +
                std::to_string(n));
  p = end;
  out.reserve(count * components);
  read_numbers(p, count * components);
  return out;
}

// Cells of the case: the nCells of owner's note (written by write_mesh and by OpenFOAM's
// mesh writers), else the largest owner label + 1.
std::size_t cell_count(const fs::path& dir) {
  const std::string path = (dir / "constant" / "polyMesh" / "owner").string();
  const std::string text = common::read_file(path);
  const std::size_t body = text.find("\n(\n");
  if (body == std::string::npos) throw common::RunError(path + ": bad file");
  const std::size_t note = text.find("nCells:");
  if (note != std::string::npos && note < body)
    return static_cast<std::size_t>(std::strtol(text.c_str() + note + 7, nullptr, 10));
  long mx = -1;
  const char* p = text.c_str() + body + 3;
  while (*p && *p != ')') {
    char* end = nullptr;
    const long v = std::strtol(p, &end, 10);
    if (end == p) break;
    mx = std::max(mx, v);
    p = end;
    while (*p == '\n' || *p == ' ') ++p;
  }
  return static_cast<std::size_t>(mx + 1);
}

}  // namespace

std::string project_dir() {
  const char* e = std::getenv("WM_PROJECT_DIR");
  return e && *e ? e : "/usr/share/openfoam";
}

std::string solver_path() {
  if (const char* e = std::getenv("FRACPIPE_DARCYFOAM"); e && *e) return e;
#ifdef FRACPIPE_DARCYFOAM_PATH
  return FRACPIPE_DARCYFOAM_PATH;
#else
  return "";
#endif
}

void write_case(const std::string& dir_name, const Case& c, const Options& options) {
  const Grid& g = c.grid;
  g.validate();
  if (!(std::isfinite(c.fluid.viscosity) && c.fluid.viscosity > 0))
    bad("fluid.viscosity", "must be > 0 (Pa s)");
  if (!(std::isfinite(c.fluid.total_compressibility) && c.fluid.total_compressibility > 0))
    bad("fluid.total_compressibility", "must be > 0 (1/Pa)");
  if (!(std::isfinite(c.dt) && c.dt > 0)) bad("dt", "must be > 0 (s)");
  if (c.steps <= 0) bad("steps", "must be > 0");
  if (!c.initial_pressure.empty() &&
      c.initial_pressure.size() != static_cast<std::size_t>(g.cells()))
    bad("initial_pressure", "needs one value per cell");
  if (options.linear_solver != "GAMG" && options.linear_solver != "PCG")
    bad("linear_solver", "expected GAMG or PCG, got " + options.linear_solver);
  if (!(options.tolerance > 0)) bad("tolerance", "must be > 0");
  if (!(options.balance_tolerance > 0)) bad("balance_tolerance", "must be > 0");
  if (!(options.correction_rel_tol > 0 && options.correction_rel_tol < 1))
    bad("correction_rel_tol", "must be in (0, 1)");
  if (options.max_balance_corrections < 0) bad("max_balance_corrections", "must be >= 0");
  if (options.write_interval <= 0) bad("write_interval", "must be > 0");
  if (options.processors <= 0) bad("processors", "must be > 0");
  const auto wi = well_indices(c);

  const fs::path dir(dir_name);
  std::error_code ec;
  for (const char* sub : {"system", "constant", "0", "postProcessing"})
    fs::remove_all(dir / sub, ec);
  std::vector<fs::path> stale;  // time folders and processorN/ of an earlier case
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    char* end = nullptr;
    std::strtod(name.c_str(), &end);
    const bool time = !name.empty() && *end == '\0';
    const bool processor = name.rfind("processor", 0) == 0 && name.size() > 9 &&
                           std::all_of(name.begin() + 9, name.end(), ::isdigit);
    if (e.is_directory() && (time || processor)) stale.push_back(e.path());
  }
  for (const fs::path& p : stale) fs::remove_all(p, ec);
  fs::create_directories(dir / "constant" / "polyMesh");
  fs::create_directories(dir / "system");
  fs::create_directories(dir / "0");

  write_mesh(dir / "constant" / "polyMesh", g);

  std::string s = header("dictionary", "constant", "transportProperties");
  s += "mu " + num(c.fluid.viscosity) + ";\nct " + num(c.fluid.total_compressibility) + ";\n";
  write_text(dir / "constant" / "transportProperties", s);

  // A given WI goes into the wells file as its geometric part (m^3, the solver divides by
  // mu again); a well with any given index has them all written, Peaceman's for the rest.
  s = header("dictionary", "constant", "wells");
  s += "wells\n{\n";
  for (std::size_t w = 0; w < c.wells.size(); ++w) {
    const Well& well = c.wells[w];
    s += "    " + well.name + "\n    {\n        mode " +
         (well.control == WellControl::kRate ? "rate" : "bhp") + ";\n        value " +
         num(well.target) + ";\n        cells (";
    for (const Completion& cp : well.completions)
      s += " " + std::to_string(g.index(cp.i, cp.j, cp.k));
    s += " );\n";
    // Peaceman's index is left to the solver, from the K of the time folder it starts
    // from, so that an edited K (restart) moves the index too, as in the built-in model.
    const bool given = std::any_of(well.completions.begin(), well.completions.end(),
                                   [](const Completion& cp) { return cp.well_index > 0; });
    if (given) {
      s += "        WI (";
      for (double v : wi[w]) s += " " + num(v * c.fluid.viscosity);
      s += " );\n";
    } else {
      s += "        rw " + num(well.radius) + ";\n        skin " + num(well.skin) + ";\n";
    }
    s += "    }\n";
  }
  s += "}\n";
  write_text(dir / "constant" / "wells", s);

  write_control_dict(dir, c.dt, c.dt * c.steps, options.write_interval);
  write_text(dir / "system" / "fvSchemes",
             header("dictionary", "system", "fvSchemes") +
                 "ddtSchemes { default Euler; }\ngradSchemes { default Gauss linear; }\n"
                 "divSchemes { default none; }\n"
                 "laplacianSchemes { default Gauss linear uncorrected; }\n"
                 "interpolationSchemes { default linear; }\n"
                 "snGradSchemes { default uncorrected; }\n");
  const std::string solver = options.linear_solver == "GAMG"
                                 ? "solver GAMG; smoother GaussSeidel; nCellsInCoarsestLevel 10;"
                                 : "solver PCG; preconditioner DIC;";
  // p: the step's solve; pCorr: the mass-balance corrections (a residual solved from zero:
  // the normalised residual starts at 1, so relTol is what stops it); massBalance: the
  // solver corrects until |accumulation - well volume| <= balance_tolerance * the step's
  // flow (options.hpp).
  write_text(dir / "system" / "fvSolution",
             header("dictionary", "system", "fvSolution") + "solvers\n{\n    p\n    {\n        " +
                 solver + "\n        tolerance " + num(options.tolerance) +
                 ";\n        relTol 0;\n        maxIter 10000;\n    }\n    pCorr\n    {\n        " +
                 solver + "\n        tolerance 1e-12;\n        relTol " +
                 num(options.correction_rel_tol) +
                 ";\n        maxIter 10000;\n    }\n}\n\nmassBalance\n{\n    tolerance " +
                 num(options.balance_tolerance) + ";\n    maxCorrections " +
                 std::to_string(options.max_balance_corrections) + ";\n}\n");

  if (options.processors > 1) {
    // Slabs of a Cartesian grid (method simple): each prime factor of N, largest first,
    // splits the direction with the most cells per part. (Debian's openfoam links the
    // dummy scotchDecomp, so method scotch is not available.)
    std::array<int, 3> n{1, 1, 1};
    const std::array<int, 3> cells{g.nx, g.ny, g.nz};
    std::vector<int> primes;
    for (int m = options.processors, f = 2; m > 1;)
      if (m % f == 0)
        primes.push_back(f), m /= f;
      else
        ++f;
    std::sort(primes.rbegin(), primes.rend());
    for (int f : primes) {
      int best = 0;
      for (int a = 1; a < 3; ++a)
        if (static_cast<double>(cells[a]) / n[a] > static_cast<double>(cells[best]) / n[best])
          best = a;
      n[best] *= f;
    }
    for (int a = 0; a < 3; ++a)
      if (n[a] > cells[a])
        bad("processors", std::to_string(options.processors) +
                              " processors do not split the grid into slabs of whole cells");
    write_text(dir / "system" / "decomposeParDict",
               header("dictionary", "system", "decomposeParDict") + "numberOfSubdomains " +
                   std::to_string(options.processors) + ";\nmethod          simple;\n" +
                   "simpleCoeffs\n{\n    n               (" + std::to_string(n[0]) + " " +
                   std::to_string(n[1]) + " " + std::to_string(n[2]) +
                   ");\n    delta           0.001;\n}\n");
  }

  std::vector<double> p0 = c.initial_pressure;
  if (p0.empty()) p0.assign(g.cells(), c.fluid.reference_pressure);
  write_text(dir / "0" / "p", scalar_field_text("p", "0", kPressureDims, p0));
  write_text(dir / "0" / "porosity",
             scalar_field_text("porosity", "0", "[0 0 0 0 0 0 0]", g.porosity));
  write_text(dir / "0" / "K", permeability_text("0", g.kx, g.ky, g.kz));
}

void extend(const std::string& dir_name, int steps) {
  if (steps <= 0) bad("steps", "must be > 0");
  const fs::path dir(dir_name);
  const fs::path cd = dir / "system" / "controlDict";
  const double dt = dict_value(cd, "deltaT");
  const int interval = static_cast<int>(dict_value(cd, "writeInterval"));
  const auto times = time_folders(dir_name);
  if (times.empty()) throw common::RunError(dir_name + ": no time folder to continue from");
  write_control_dict(dir, dt, std::stod(times.back()) + steps * dt, interval);
}

namespace {

// Runs argv + {-case, DIR} with its log in DIR/log.APP (the next free name).
RunInfo run_logged(const std::string& dir, const std::string& app,
                   const std::vector<std::string>& argv) {
  RunInfo info;
  info.log = log_name(dir, app);
  std::vector<std::string> args = argv;
  args.push_back("-case");
  args.push_back(dir);
  const auto t0 = std::chrono::steady_clock::now();
  const int status = common::run_program(args, info.log, {{"WM_PROJECT_DIR", project_dir()}});
  info.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (status != 0)
    throw common::RunError(argv[0] + " failed on case " + dir + " (exit status " +
                           std::to_string(status) + "); see its log " + info.log);
  return info;
}

}  // namespace

RunInfo run_utility(const std::string& dir, const std::vector<std::string>& argv) {
  if (argv.empty()) throw common::RunError("run_utility: no program");
  return run_logged(dir, fs::path(argv[0]).filename().string(), argv);
}

int case_processors(const std::string& dir) {
  const fs::path dict = fs::path(dir) / "system" / "decomposeParDict";
  if (!fs::exists(dict)) return 1;
  const double n = dict_value(dict, "numberOfSubdomains");
  if (!(n >= 1 && n == std::floor(n)))
    throw common::RunError(dict.string() + ": numberOfSubdomains must be a whole number >= 1");
  return static_cast<int>(n);
}

RunInfo run(const std::string& dir) {
  const std::string solver = solver_path();
  if (solver.empty() || !fs::exists(solver))
    throw common::RunError(
        "fracpipeDarcyFoam is not built (" + (solver.empty() ? "no path" : solver) +
        "): run flow/openfoam/fetch_headers.sh (setup.sh does) and reconfigure, or set "
        "FRACPIPE_DARCYFOAM; case " +
        dir + ", log " + (fs::path(dir) / "log.fracpipeDarcyFoam").string());
  const int n = case_processors(dir);
  if (n == 1) return run_utility(dir, {solver});
  const auto t0 = std::chrono::steady_clock::now();
  run_utility(dir, {"decomposePar", "-force", "-latestTime"});
  RunInfo info = run_logged(dir, "fracpipeDarcyFoam",
                            {"mpirun", "-np", std::to_string(n), solver, "-parallel"});
  run_utility(dir, {"reconstructPar", "-newTimes"});
  info.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  info.processors = n;
  return info;
}

void check_mesh(const std::string& dir) {
  const RunInfo info = run_utility(dir, {"checkMesh"});
  if (common::read_file(info.log).find("Mesh OK.") == std::string::npos)
    throw common::RunError("checkMesh found problems in case " + dir + "; see its log " + info.log);
}

std::vector<std::string> time_folders(const std::string& dir) {
  std::vector<std::pair<double, std::string>> t;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_directory()) continue;
    const std::string name = e.path().filename().string();
    char* end = nullptr;
    const double v = std::strtod(name.c_str(), &end);
    if (!name.empty() && *end == '\0') t.emplace_back(v, name);
  }
  std::sort(t.begin(), t.end());
  std::vector<std::string> out;
  for (auto& x : t) out.push_back(x.second);
  return out;
}

std::vector<double> read_scalar_field(const std::string& dir, const std::string& time,
                                      const std::string& name) {
  return parse_internal_field((fs::path(dir) / time / name).string(), 1, cell_count(dir));
}

std::vector<std::vector<double>> read_permeability(const std::string& dir,
                                                   const std::string& time) {
  const std::size_t n = cell_count(dir);
  const auto v = parse_internal_field((fs::path(dir) / time / "K").string(), 3, n);
  std::vector<std::vector<double>> k(3, std::vector<double>(n));
  for (std::size_t c = 0; c < n; ++c)
    for (int a = 0; a < 3; ++a) k[a][c] = v[3 * c + a];
  return k;
}

void write_pressure(const std::string& dir, const std::string& time, const std::vector<double>& p) {
  if (p.size() != cell_count(dir)) bad("pressure", "needs one value per cell");
  write_text(fs::path(dir) / time / "p", scalar_field_text("p", time, kPressureDims, p));
}

void write_permeability(const std::string& dir, const std::string& time,
                        const std::vector<double>& kx, const std::vector<double>& ky,
                        const std::vector<double>& kz) {
  const std::size_t n = cell_count(dir);
  if (kx.size() != n || ky.size() != n || kz.size() != n)
    bad("permeability", "needs one value per cell for kx, ky and kz");
  write_text(fs::path(dir) / time / "K", permeability_text(time, kx, ky, kz));
}

Series read_results(const std::string& dir, bool keep_pressures) {
  Series s;
  // Well order: as in constant/wells.
  {
    std::istringstream in(common::read_file((fs::path(dir) / "constant" / "wells").string()));
    std::string line, prev;
    while (std::getline(in, line)) {
      if (line == "    {" && !prev.empty()) s.well_names.push_back(prev.substr(4));
      prev = line;
    }
  }
  std::map<std::string, std::size_t> index;
  for (std::size_t w = 0; w < s.well_names.size(); ++w) index[s.well_names[w]] = w;
  s.rate.assign(s.well_names.size(), {});
  s.bhp.assign(s.well_names.size(), {});

  const std::string wells_csv = (fs::path(dir) / "postProcessing" / "wells.csv").string();
  std::istringstream in(common::read_file(wells_csv));
  std::string line;
  std::getline(in, line);
  if (line != "time,well,mode,rate,bhp") throw common::RunError(wells_csv + ": bad header");
  while (std::getline(in, line)) {
    const auto f = split_csv(line);
    if (f.size() != 5 || !index.count(f[1]))
      throw common::RunError(wells_csv + ": bad row " + line);
    const std::size_t w = index[f[1]];
    s.rate[w].push_back(std::stod(f[3]));
    s.bhp[w].push_back(std::stod(f[4]));
  }
  const std::string balance_csv = (fs::path(dir) / "postProcessing" / "balance.csv").string();
  std::istringstream bin(common::read_file(balance_csv));
  std::getline(bin, line);
  while (std::getline(bin, line)) {
    const auto f = split_csv(line);
    if (f.size() != 4) throw common::RunError(balance_csv + ": bad row " + line);
    s.time.push_back(std::stod(f[0]));
    s.mass_balance_error.push_back(std::stod(f[3]));
  }
  if (keep_pressures) {
    const auto times = time_folders(dir);
    for (std::size_t t = 1; t < times.size(); ++t)
      s.pressure.push_back(read_scalar_field(dir, times[t], "p"));
  }
  return s;
}

Series run_case(const std::string& dir, const Case& c, const Options& options,
                bool keep_pressures) {
  fs::create_directories(dir);
  write_case(dir, c, options);
  run(dir);
  return read_results(dir, keep_pressures);
}

}  // namespace openfoam
}  // namespace flow
