#include "flow/grid.hpp"

#include <hdf5.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "common/error.hpp"
#include "common/h5.hpp"

namespace flow {
namespace {

[[noreturn]] void bad(const std::string& file, const std::string& key, const std::string& what) {
  throw common::InputError(common::Location{file, 0}, key, what);
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Checks one per-cell array; `file` is empty for grids built in code.
void check_field(const std::string& file, const std::string& key, const std::vector<double>& v,
                 long n, bool porosity) {
  if (static_cast<long>(v.size()) != n)
    bad(file, key,
        "expected one value per cell (" + std::to_string(n) + "), got " + std::to_string(v.size()));
  for (long c = 0; c < n; ++c) {
    const double x = v[c];
    if (porosity) {
      if (!(std::isfinite(x) && x > 0 && x <= 1))
        bad(file, key + "[" + std::to_string(c) + "]", "porosity must be in (0, 1], got " + num(x));
    } else if (!(std::isfinite(x) && x >= 0)) {
      bad(file, key + "[" + std::to_string(c) + "]",
          "permeability must be finite and >= 0 (m^2), got " + num(x));
    }
  }
}

void validate_in(const Grid& g, const std::string& file, const std::string& prefix) {
  if (g.nx <= 0 || g.ny <= 0 || g.nz <= 0)
    bad(file, prefix + "nx",
        "the grid needs at least one cell in each direction, got nx = " + std::to_string(g.nx) +
            ", ny = " + std::to_string(g.ny) + ", nz = " + std::to_string(g.nz));
  if (g.cells() > 2147483647L / 8)
    bad(file, prefix + "nx", "too many cells (" + std::to_string(g.cells()) + ")");
  const char* names[3] = {"dx", "dy", "dz"};
  const double sizes[3] = {g.dx, g.dy, g.dz};
  for (int d = 0; d < 3; ++d)
    if (!(std::isfinite(sizes[d]) && sizes[d] > 0))
      bad(file, prefix + names[d], "cell size must be finite and > 0 (m), got " + num(sizes[d]));
  for (int d = 0; d < 3; ++d)
    if (!std::isfinite(g.origin[d])) bad(file, prefix + "origin", "origin must be finite");
  const long n = g.cells();
  check_field(file, prefix + "kx", g.kx, n, false);
  check_field(file, prefix + "ky", g.ky, n, false);
  check_field(file, prefix + "kz", g.kz, n, false);
  check_field(file, prefix + "porosity", g.porosity, n, true);
  if (!g.fracture.empty() && static_cast<long>(g.fracture.size()) != n)
    bad(file, prefix + "fracture",
        "expected one value per cell (" + std::to_string(n) + ") or none, got " +
            std::to_string(g.fracture.size()));
}

// Closes any HDF5 handle on scope exit.
class Handle {
 public:
  explicit Handle(hid_t id) : id_(id) {}
  ~Handle() {
    if (id_ >= 0) H5Idec_ref(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  operator hid_t() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
};

[[noreturn]] void h5_fail(const std::string& file, const std::string& what) {
  H5Eclear2(H5E_DEFAULT);
  throw common::RunError(file + ": " + what);
}

void write_3d(hid_t file, const std::string& fname, const char* name, hid_t mem_type,
              hid_t file_type, const void* data, const Grid& g, const char* units) {
  const hsize_t dims[3] = {static_cast<hsize_t>(g.nz), static_cast<hsize_t>(g.ny),
                           static_cast<hsize_t>(g.nx)};
  Handle space(H5Screate_simple(3, dims, nullptr));
  Handle ds(H5Dcreate2(file, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  if (!space.ok() || !ds.ok()) h5_fail(fname, std::string("cannot create dataset ") + name);
  if (H5Dwrite(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    h5_fail(fname, std::string("cannot write dataset ") + name);
  Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  Handle aspace(H5Screate(H5S_SCALAR));
  Handle attr(H5Acreate2(ds, "units", type, aspace, H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.ok() || H5Awrite(attr, type, &units) < 0)
    h5_fail(fname, std::string("cannot write attribute units of ") + name);
}

void write_root_attribute(hid_t file, const std::string& fname, const char* name, hid_t mem_type,
                          hid_t file_type, const void* value, hsize_t count) {
  Handle space(count == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &count, nullptr));
  Handle attr(H5Acreate2(file, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT));
  if (!attr.ok() || H5Awrite(attr, mem_type, value) < 0)
    h5_fail(fname, std::string("cannot write attribute ") + name);
}

void check_shape(const common::H5Reader& r, const std::string& file, const std::string& name,
                 const Grid& g) {
  if (!r.exists(name)) bad(file, name, "missing dataset (expected shape [nz][ny][nx])");
  const auto shape = r.shape(name);
  const bool ok = shape.size() == 3 && shape[0] == static_cast<std::size_t>(g.nz) &&
                  shape[1] == static_cast<std::size_t>(g.ny) &&
                  shape[2] == static_cast<std::size_t>(g.nx);
  if (!ok) {
    std::string s;
    for (std::size_t d = 0; d < shape.size(); ++d) s += (d ? " x " : "") + std::to_string(shape[d]);
    bad(file, name,
        "expected shape [nz][ny][nx] = " + std::to_string(g.nz) + " x " + std::to_string(g.ny) +
            " x " + std::to_string(g.nx) + ", got " + (s.empty() ? "a scalar" : s));
  }
}

std::vector<double> read_field(const common::H5Reader& r, const std::string& file,
                               const std::string& name, const Grid& g) {
  check_shape(r, file, name, g);
  return r.read_double(name);
}

std::array<double, 3> read_origin(const std::string& file) {
  Handle f(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f.ok()) h5_fail(file, "cannot open HDF5 file");
  if (H5Aexists(f, "origin") <= 0) bad(file, "origin", "missing root attribute (3 values, m)");
  Handle attr(H5Aopen(f, "origin", H5P_DEFAULT));
  Handle space(H5Aget_space(attr));
  if (!attr.ok() || !space.ok()) h5_fail(file, "cannot open attribute origin");
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n != 3) bad(file, "origin", "expected 3 values (x, y, z in m), got " + std::to_string(n));
  std::array<double, 3> o{};
  if (H5Aread(attr, H5T_NATIVE_DOUBLE, o.data()) < 0) h5_fail(file, "cannot read attribute origin");
  return o;
}

}  // namespace

Grid Grid::uniform(int nx, int ny, int nz, double dx, double dy, double dz, double k, double phi) {
  Grid g;
  g.nx = nx;
  g.ny = ny;
  g.nz = nz;
  g.dx = dx;
  g.dy = dy;
  g.dz = dz;
  const long n = nx > 0 && ny > 0 && nz > 0 ? g.cells() : 0;
  g.kx.assign(n, k);
  g.ky.assign(n, k);
  g.kz.assign(n, k);
  g.porosity.assign(n, phi);
  g.fracture.assign(n, 0);
  return g;
}

std::array<double, 3> Grid::center(int c) const {
  const int i = c % nx, j = (c / nx) % ny, k = c / (nx * ny);
  return {origin[0] + (i + 0.5) * dx, origin[1] + (j + 0.5) * dy, origin[2] + (k + 0.5) * dz};
}

void Grid::validate() const {
  validate_in(*this, "", "grid.");
}

void write_grid_h5(const Grid& g, const std::string& path) {
  g.validate();
  const std::string tmp = path + ".tmp";
  {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    Handle file(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
    if (!file.ok()) h5_fail(tmp, "cannot create HDF5 file");
    write_3d(file, tmp, "kx", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, g.kx.data(), g, "m^2");
    write_3d(file, tmp, "ky", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, g.ky.data(), g, "m^2");
    write_3d(file, tmp, "kz", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, g.kz.data(), g, "m^2");
    write_3d(file, tmp, "porosity", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, g.porosity.data(), g, "1");
    const std::vector<std::int32_t> zeros(g.fracture.empty() ? g.cells() : 0, 0);
    write_3d(file, tmp, "fracture", H5T_NATIVE_INT32, H5T_STD_I32LE,
             g.fracture.empty() ? zeros.data() : g.fracture.data(), g, "1");
    const std::int64_t n[3] = {g.nx, g.ny, g.nz};
    const char* nn[3] = {"nx", "ny", "nz"};
    const double d[3] = {g.dx, g.dy, g.dz};
    const char* dn[3] = {"dx", "dy", "dz"};
    for (int a = 0; a < 3; ++a) {
      write_root_attribute(file, tmp, nn[a], H5T_NATIVE_INT64, H5T_STD_I64LE, &n[a], 1);
      write_root_attribute(file, tmp, dn[a], H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, &d[a], 1);
    }
    write_root_attribute(file, tmp, "origin", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, g.origin.data(),
                         3);
    Handle type(H5Tcopy(H5T_C_S1));
    H5Tset_size(type, H5T_VARIABLE);
    H5Tset_cset(type, H5T_CSET_UTF8);
    const char* units = "SI";
    write_root_attribute(file, tmp, "units", type, type, &units, 1);
    if (H5Fflush(file, H5F_SCOPE_GLOBAL) < 0) h5_fail(tmp, "cannot flush HDF5 file");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw common::RunError(tmp + ": cannot rename to " + path + ": " + ec.message());
}

Grid read_grid_h5(const std::string& path) {
  const common::H5Reader r(path);
  Grid g;
  const char* nn[3] = {"nx", "ny", "nz"};
  int* n[3] = {&g.nx, &g.ny, &g.nz};
  for (int a = 0; a < 3; ++a) {
    std::int64_t v = 0;
    try {
      v = r.read_int_attribute("/", nn[a]);
    } catch (const common::RunError& e) {
      bad(path, nn[a], std::string("missing or not an integer root attribute (") + e.what() + ")");
    }
    if (v <= 0 || v > 1000000000)
      bad(path, nn[a],
          "the grid needs at least one cell in each direction, got " + std::to_string(v));
    *n[a] = static_cast<int>(v);
  }
  const char* dn[3] = {"dx", "dy", "dz"};
  double* d[3] = {&g.dx, &g.dy, &g.dz};
  for (int a = 0; a < 3; ++a) {
    try {
      *d[a] = r.read_double_attribute("/", dn[a]);
    } catch (const common::RunError& e) {
      bad(path, dn[a], std::string("missing root attribute (m) (") + e.what() + ")");
    }
  }
  g.origin = read_origin(path);
  g.kx = read_field(r, path, "kx", g);
  g.ky = read_field(r, path, "ky", g);
  g.kz = read_field(r, path, "kz", g);
  g.porosity = read_field(r, path, "porosity", g);
  if (r.exists("fracture")) {
    check_shape(r, path, "fracture", g);
    const auto mask = r.read_int("fracture");
    g.fracture.assign(mask.begin(), mask.end());
  } else {
    g.fracture.assign(g.cells(), 0);
  }
  validate_in(g, path, "");
  return g;
}

}  // namespace flow
