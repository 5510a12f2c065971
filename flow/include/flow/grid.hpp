#pragma once
// Cartesian reservoir grid shared by the mapper (which writes it) and the forward models
// (which read it). SI throughout: metres, m^2, fraction.
//
// Cell (i, j, k) has index i + nx (j + ny k): x runs fastest, so the per-cell arrays are
// the row-major [nz][ny][nx] arrays of grid.h5 (INTERFACES.md, mapper output).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace flow {

struct Grid {
  int nx = 0, ny = 0, nz = 0;
  double dx = 0, dy = 0, dz = 0;       // cell sizes (m)
  std::array<double, 3> origin{};      // lower corner of cell (0, 0, 0) (m)
  std::vector<double> kx, ky, kz;      // permeability per cell (m^2)
  std::vector<double> porosity;        // per cell, fraction in (0, 1]
  std::vector<std::int32_t> fracture;  // per cell, 1 when the mapper put a fracture there

  // A homogeneous grid: every cell gets permeability k (all directions) and porosity phi.
  static Grid uniform(int nx, int ny, int nz, double dx, double dy, double dz, double k,
                      double phi);

  long cells() const { return static_cast<long>(nx) * ny * nz; }
  int index(int i, int j, int k) const { return i + nx * (j + ny * k); }
  bool contains(int i, int j, int k) const {
    return i >= 0 && i < nx && j >= 0 && j < ny && k >= 0 && k < nz;
  }
  double cell_volume() const { return dx * dy * dz; }
  // Centre of cell c (m).
  std::array<double, 3> center(int c) const;

  // Throws common::InputError ("grid.kx[17]: permeability must be finite and >= 0, got -1")
  // for: zero or negative cell counts, non-positive or non-finite sizes, arrays of the wrong
  // length, negative or non-finite permeability, porosity outside (0, 1]. An empty
  // `fracture` is accepted (no fracture cells).
  void validate() const;
};

// grid.h5 in the mapper's layout (INTERFACES.md): /kx, /ky, /kz, /porosity (float64,
// shape [nz][ny][nx]), /fracture (int32, same shape), root attributes nx, ny, nz (int64),
// dx, dy, dz (float64, m) and origin (float64[3], m), units = "SI"; each dataset carries
// its unit in an attribute `units`. Written under PATH.tmp and renamed when complete.
// Validates first (InputError); HDF5 failures are common::RunError.
void write_grid_h5(const Grid& grid, const std::string& path);

// Reads and validates a grid.h5. A missing or mis-shaped dataset or attribute, or invalid
// values, throw common::InputError naming the file and the dataset; /fracture is optional
// (absent: no fracture cells). An unreadable file is common::RunError.
Grid read_grid_h5(const std::string& path);

}  // namespace flow
