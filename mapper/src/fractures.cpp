#include "mapper/fractures.hpp"

#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "common/error.hpp"
#include "common/h5.hpp"

namespace mapper {

double Segment::length() const {
  return std::hypot(x1 - x0, y1 - y0);
}

FractureSet read_fractures(const std::string& path, double min_aperture,
                           const std::string& config_file, int config_line) {
  const common::Location where{config_file, config_line};
  const std::string key = "fractures.file";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw common::InputError(where, key,
                             fmt::format("fracture file '{}' does not exist (expected a "
                                         "fracsim result.h5)",
                                         path));
  std::unique_ptr<common::H5Reader> h;
  try {
    h = std::make_unique<common::H5Reader>(path);
  } catch (const common::RunError& e) {
    throw common::InputError(where, key,
                             fmt::format("'{}' is not a readable HDF5 file: {}", path, e.what()));
  }
  for (const char* name : {"x0", "y0", "x1", "y1", "aperture"}) {
    if (!h->exists("/fractures") || !h->exists(std::string("/fractures/") + name))
      throw common::InputError(where, key,
                               fmt::format("'{}' has no /fractures/{} (expected fracsim's "
                                           "/fractures/x0, y0, x1, y1, aperture)",
                                           path, name));
  }
  const auto x0 = h->read_double("/fractures/x0"), y0 = h->read_double("/fractures/y0"),
             x1 = h->read_double("/fractures/x1"), y1 = h->read_double("/fractures/y1"),
             ap = h->read_double("/fractures/aperture");
  std::vector<std::int64_t> kind;
  if (h->exists("/fractures/kind")) kind = h->read_int("/fractures/kind");
  const std::size_t n = x0.size();
  if (y0.size() != n || x1.size() != n || y1.size() != n || ap.size() != n ||
      (!kind.empty() && kind.size() != n))
    throw common::InputError(where, key,
                             fmt::format("'{}': /fractures datasets differ in length", path));
  FractureSet set;
  set.file = path;
  if (h->exists("/")) {
    try {
      set.seed = h->read_int_attribute("/", "seed");
    } catch (const std::exception&) {
    }
    try {
      set.scene = h->read_string_attribute("/", "scene");
    } catch (const std::exception&) {
    }
    try {
      set.version = h->read_string_attribute("/", "version");
    } catch (const std::exception&) {
    }
  }
  set.segments.reserve(n);
  for (std::size_t r = 0; r < n; ++r) {
    const std::string row = fmt::format("{}: fractures[{}]", path, r);
    if (!std::isfinite(x0[r]) || !std::isfinite(y0[r]) || !std::isfinite(x1[r]) ||
        !std::isfinite(y1[r]))
      throw common::InputError(where, key, row + ": end points must be finite");
    if (!std::isfinite(ap[r]) || ap[r] < 0)
      throw common::InputError(
          where, key, fmt::format("{}: aperture = {} m: expected a finite value >= 0", row, ap[r]));
    Segment s;
    s.x0 = x0[r];
    s.y0 = y0[r];
    s.x1 = x1[r];
    s.y1 = y1[r];
    s.aperture = std::max(ap[r], min_aperture);
    s.conductivity = parallel_plate_conductivity(s.aperture);
    s.kind = kind.empty() ? 0 : static_cast<std::int32_t>(kind[r]);
    set.segments.push_back(s);
  }
  return set;
}

}  // namespace mapper
