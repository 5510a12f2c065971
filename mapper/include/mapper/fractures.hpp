#pragma once
// Fracture segments as fracsim writes them (INTERFACES.md, /fractures/*): one row per open
// segment, SI.
#include <cstdint>
#include <string>
#include <vector>

namespace mapper {

struct Segment {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // end points (m)
  double aperture = 0;                    // b (m)
  // Conductivity k_f b (m^3) per unit fracture height; parallel plates: k_f = b^2 / 12.
  double conductivity = 0;
  std::int32_t kind = 0;  // 0 hydraulic, 1 natural
  double length() const;
};

// What a fracsim result.h5 says about where it came from (for summary.json).
struct FractureSet {
  std::vector<Segment> segments;
  std::string file;
  long seed = 0;
  std::string scene;    // the scene text (root attribute "scene"), "" when absent
  std::string version;  // fracsim version, "" when absent
};

// k_f b of a parallel-plate gap: b^3 / 12.
inline double parallel_plate_conductivity(double b) {
  return b * b * b / 12.0;
}

// Reads /fractures/{x0,y0,x1,y1,aperture[,kind]}. Throws common::InputError (located at
// `key` of `where`) when the file is missing, is not HDF5, has no /fractures, has datasets
// of different lengths, non-finite coordinates or a negative aperture ("fractures[17]").
// Apertures below min_aperture are raised to it.
FractureSet read_fractures(const std::string& path, double min_aperture = 0,
                           const std::string& config_file = "", int config_line = 0);

}  // namespace mapper
