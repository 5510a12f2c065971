#pragma once
// Zigzag mapping of fracture segments onto a Cartesian grid (DESIGN 4, seed ch. 6) and the
// planar orthogonal equivalent (seed ch. 6, model 2). SI throughout.
//
// Zigzag: each segment is rasterised as a 4-connected staircase of the cells it passes
// (rasterise()). Flow along the staircase alternates x-steps and y-steps; the conductivity
// k_f b_f of the fracture (seed eq. 6.1) is given to the cell as k_cell w_cell, with w_cell
// the cell width normal to the step: kx = C / dy for x-steps, ky = C / dx for y-steps.
//
// Path-length correction. A straight segment of length L at angle theta to x crosses
// L |cos| / dx cell columns and L |sin| / dy rows, so between its end cells the staircase
// runs L (|cos| + |sin|) instead of L. With kx = a C / dy and ky = a C / dx the series
// resistance of its x-steps is (L |cos| / dx) dx / (a C h) and of its y-steps
// L |sin| / (a C h), total L (|cos| + |sin|) / (a C h). The fracture's own is L / (C h), so
// a = |cos theta| + |sin theta| (1 aligned, sqrt 2 at 45 degrees) conserves the end-to-end
// transmissibility. The same a on kx and ky keeps the cell isotropic in the plane: a cell
// of a straight run only touches matrix across its other faces, which the harmonic
// two-point average makes negligible for a permeable-fracture / tight-matrix contrast.
//
// Several segments in one cell (fracsim writes one short segment per broken bond) are
// combined per cell, series along the fracture and parallel across it, with no need to
// know which segments form one fracture (fracsim's face segments do not share end
// points). The pieces of the cell are split into two direction clusters: those within 60
// degrees of the principal axis of the cell's pieces (tensor sum l t t^T), and the rest (a
// fracture crossing at a large angle). In a cluster with axis e, each piece covers the
// interval of its projection on e and carries C |t.e| per unit projected length there;
// over the covered range R = integral ds / sum(C |t.e|) (pieces one after another add in
// series, overlapping ones in parallel) and the cluster's conductance is
//   G = (|e_x| + |e_y|) S / R,   S = the covered projected length,
// i.e. the path-length correction of a staircase along e times the harmonic (series)
// conductivity. The two clusters add in parallel. So: a straight fracture cut into pieces
// maps exactly as the whole (G = a C); a pinch shorter than a cell keeps its resistance in
// that cell; a fracture that wiggles inside a cell gets the correction of its mean
// direction, not of its segments, and the resistance of its longer path; two fractures in
// one cell (parallel or crossing) add, C1 + C2. The kx = ky = G / w assignment makes a
// crossing cell's extra conductivity available in both directions (a local overestimate
// of one cell). Remaining error: a cell the staircase passes through is charged
// (transit length) / G, and a cell where the fracture only clips a corner has a transit
// length larger than a S; averaged along a fracture this cancels, but a pinch that falls
// in such a cell is over-charged (tests/mapper/verification_zigzag.cpp, curved fracture:
// -4.6% with a 1.6 m pinch at C x 0.027 and 1 m cells, 0.08% without it). A pinch shorter
// than a cell that dominates the whole fracture's resistance (one 0.55 m segment at
// C / 1000 on the same arc) is under-estimated by 39% at 1 m cells and 16% at 1/3 m (the
// former arithmetic mean: +161% and +45%). Exact per cell would be G = (staircase transit
// length) / R instead of a S / R; not done.
//
// Vertical direction: kz = C l / (dx dy), l the fracture length in the cell (flow along the
// fracture plane, no staircase). Pore volume: the open volume b l h of each piece goes to
// its cell; the fracture's bulk b l h / phi_f replaces matrix, so
// phi_cell V = phi_m (V - V_f / phi_f) + V_f and the fracture pore volume is conserved to
// round-off (checked, reported as fracture_pore_volume_error).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "flow/grid.hpp"
#include "mapper/fractures.hpp"

namespace mapper {

struct GridSpec {
  int nx = 0, ny = 0, nz = 1;
  double dx = 0, dy = 0, dz = 1;  // dz: layer thickness (2D: the out-of-plane thickness)
  double x0 = 0, y0 = 0, z0 = 0;  // origin (lower corner)
};

struct Layer {
  double y_min = 0, y_max = 0;  // cells whose centre y is in [y_min, y_max)
  double permeability = 0, porosity = 0;
};

struct Matrix {
  double permeability = 0;  // kx = ky (m^2)
  double kz_ratio = 1;      // kz = kz_ratio kx
  double porosity = 0.1;
  std::vector<Layer> layers;  // override by y range, later ones win
};

struct MapOptions {
  double fracture_porosity = 0.3;  // phi_f of the fracture bulk volume
  // Fracture height (m); 0 = the whole grid height nz dz. Fractures occupy the layers whose
  // centres lie within the height, centred on the grid's mid-height; conductivity and
  // volume are scaled so the given height is honoured exactly.
  double height = 0;
  bool path_correction = true;  // the |cos| + |sin| factor (off only to show its effect)
  // Largest permeability of a fracture cell (m^2; 0: none), applied to kx, ky and kz after
  // the mapping (mapping.max_permeability). A reservoir engineer's usual cap: a fracture
  // above it is still infinitely conductive against the matrix, and the contrast that stalls
  // a black-oil solver goes (docs/mapper.md).
  double max_permeability = 0;
};

// One cell crossed by a segment and the length of the segment inside it.
struct Piece {
  int i = 0, j = 0;
  double length = 0;
};

// 4-connected staircase of the cells a segment passes (Amanatides-Woo traversal; through a
// corner it steps in x first, giving the corner cell a zero-length piece). The segment
// must lie inside the grid; end points on the far boundary belong to the last cell.
std::vector<Piece> rasterise(const Segment& s, const GridSpec& g);

// Throws common::InputError ("fractures[3]: end point (x, y) outside the grid [..]") for
// a segment outside the grid, and for an invalid grid spec.
void check_inside(const std::vector<Segment>& segments, const GridSpec& g,
                  const std::string& file = "");

struct MapResult {
  flow::Grid grid;
  long fracture_cells = 0;  // cells of one layer x fracture layers
  long capped_cells = 0;    // fracture cells with a direction cut to MapOptions::max_permeability
  double max_fracture_permeability = 0;  // largest kx, ky or kz of a fracture cell before the cap
  // Relative error of the summed end-to-end resistance of all segments through the cells
  // they were mapped to (path model of mapping.hpp) against sum L / (C h).
  double transmissibility_error = 0;
  double transmissibility_error_max = 0;  // largest per-segment relative error
  double pore_volume = 0;                 // sum b L h (m^3)
  double pore_volume_error = 0;           // relative, of the fracture pore volume in cells
  std::vector<Segment> mapped;            // the segments that were mapped
};

// The matrix alone (no fractures).
flow::Grid matrix_grid(const GridSpec& g, const Matrix& m);
// Zigzag mapping of `segments` (DESIGN 4).
MapResult map_zigzag(const std::vector<Segment>& segments, const GridSpec& g, const Matrix& m,
                     const MapOptions& o);

// Planar orthogonal equivalent (seed ch. 6, model 2). Segments are grouped into fractures
// by connectivity of their cells (sharing a cell or 8-neighbouring cells). Each fracture
// becomes one straight segment along its dominant axis (larger extent of its end points),
// through its length-weighted centre (snapped to the centre of its cell row or column),
// of length L_p = that extent (the seed's tip-to-tip height, Fig. 6.6), with
//   conductivity C_p = L_p / sum(L_s / C_s)   (same end-to-end transmissibility, segments
//                                              in series), and
//   aperture b_p = sum(b_s L_s) / L_p         (same open volume, the fracture capacity).
std::vector<Segment> planar_equivalent(const std::vector<Segment>& segments, const GridSpec& g);

// Half-extents helper: the grid height the fractures span.
double fracture_height(const GridSpec& g, const MapOptions& o);

}  // namespace mapper
