#include "mapper/mapping.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "common/disjoint_sets.hpp"
#include "common/error.hpp"

namespace mapper {

namespace {

void check_spec(const GridSpec& g) {
  const common::Location where{};
  if (g.nx <= 0 || g.ny <= 0 || g.nz <= 0)
    throw common::InputError(
        where, "grid",
        fmt::format("grid of {} x {} x {} cells: every count must be >= 1", g.nx, g.ny, g.nz));
  if (!(g.dx > 0) || !(g.dy > 0) || !(g.dz > 0) || !std::isfinite(g.dx) || !std::isfinite(g.dy) ||
      !std::isfinite(g.dz))
    throw common::InputError(where, "grid", "cell sizes must be finite and > 0");
}

}  // namespace

double fracture_height(const GridSpec& g, const MapOptions& o) {
  return o.height > 0 ? o.height : g.nz * g.dz;
}

void check_inside(const std::vector<Segment>& segments, const GridSpec& g,
                  const std::string& file) {
  check_spec(g);
  const double xa = g.x0, xb = g.x0 + g.nx * g.dx, ya = g.y0, yb = g.y0 + g.ny * g.dy;
  const double tol = 1e-9 * (g.nx * g.dx + g.ny * g.dy);
  for (std::size_t r = 0; r < segments.size(); ++r) {
    const Segment& s = segments[r];
    for (const auto& p : {std::array<double, 2>{s.x0, s.y0}, std::array<double, 2>{s.x1, s.y1}}) {
      if (p[0] < xa - tol || p[0] > xb + tol || p[1] < ya - tol || p[1] > yb + tol)
        throw common::InputError(
            common::Location{file, 0}, fmt::format("fractures[{}]", r),
            fmt::format("end point ({:.6g} m, {:.6g} m) is outside the grid [{:.6g}, {:.6g}] x "
                        "[{:.6g}, {:.6g}] m: enlarge grid.extent or move grid.origin",
                        p[0], p[1], xa, xb, ya, yb));
    }
    if (s.aperture < 0 || !std::isfinite(s.aperture))
      throw common::InputError(common::Location{file, 0}, fmt::format("fractures[{}]", r),
                               fmt::format("aperture = {} m: expected >= 0", s.aperture));
  }
}

std::vector<Piece> rasterise(const Segment& s, const GridSpec& g) {
  const double u0 = (s.x0 - g.x0) / g.dx, v0 = (s.y0 - g.y0) / g.dy;
  const double u1 = (s.x1 - g.x0) / g.dx, v1 = (s.y1 - g.y0) / g.dy;
  const double du = u1 - u0, dv = v1 - v0, len = s.length();
  auto cell = [](double u, int n) { return std::clamp(static_cast<int>(std::floor(u)), 0, n - 1); };
  int i = cell(u0, g.nx), j = cell(v0, g.ny);
  const int ie = cell(u1, g.nx), je = cell(v1, g.ny);
  const int si = du > 0 ? 1 : -1, sj = dv > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  double tx = du != 0 ? ((si > 0 ? i + 1 : i) - u0) / du : inf;
  double ty = dv != 0 ? ((sj > 0 ? j + 1 : j) - v0) / dv : inf;
  const double dtx = du != 0 ? 1.0 / std::abs(du) : inf, dty = dv != 0 ? 1.0 / std::abs(dv) : inf;
  std::vector<Piece> out;
  double t = 0;
  // The number of steps is known: |ie - i| + |je - j|; stop there even if rounding says
  // otherwise, so the staircase always ends in the end point's cell.
  int steps_left = std::abs(ie - i) + std::abs(je - j);
  while (true) {
    if (steps_left == 0) {
      out.push_back({i, j, std::max(0.0, 1.0 - t) * len});
      break;
    }
    const bool step_x = (i != ie) && (tx <= ty || j == je);
    const double tn = std::clamp(step_x ? tx : ty, t, 1.0);
    out.push_back({i, j, (tn - t) * len});
    t = tn;
    if (step_x) {
      i += si;
      tx += dtx;
    } else {
      j += sj;
      ty += dty;
    }
    --steps_left;
  }
  return out;
}

flow::Grid matrix_grid(const GridSpec& g, const Matrix& m) {
  check_spec(g);
  flow::Grid grid;
  grid.nx = g.nx;
  grid.ny = g.ny;
  grid.nz = g.nz;
  grid.dx = g.dx;
  grid.dy = g.dy;
  grid.dz = g.dz;
  grid.origin = {g.x0, g.y0, g.z0};
  const long n = grid.cells();
  grid.kx.assign(n, m.permeability);
  grid.ky.assign(n, m.permeability);
  grid.kz.assign(n, m.permeability * m.kz_ratio);
  grid.porosity.assign(n, m.porosity);
  grid.fracture.assign(n, 0);
  for (int j = 0; j < g.ny; ++j) {
    const double yc = g.y0 + (j + 0.5) * g.dy;
    const Layer* use = nullptr;
    for (const Layer& l : m.layers)
      if (yc >= l.y_min && yc < l.y_max) use = &l;
    if (!use) continue;
    for (int k = 0; k < g.nz; ++k)
      for (int i = 0; i < g.nx; ++i) {
        const int c = grid.index(i, j, k);
        grid.kx[c] = grid.ky[c] = use->permeability;
        grid.kz[c] = use->permeability * m.kz_ratio;
        grid.porosity[c] = use->porosity;
      }
  }
  return grid;
}

namespace {

// One piece of a segment inside a cell, for the per-cell combination (mapping.hpp).
struct CellPiece {
  double xa, ya, xb, yb;  // end points (m)
  double tx, ty;          // unit tangent of the segment
  double conductivity;    // C of the segment (m^3)
};

// Conductance of one direction cluster of pieces: series along the cluster's axis e,
// parallel across it. Each piece covers the interval of its projection on e and carries
// C |t.e| per unit projected length there; over the covered range the resistance is
// integral ds / sum(C |t.e|); G = a S / R with S the covered projected length and
// a = |e_x| + |e_y| the path-length correction of a staircase along e (1 without it).
double cluster_conductance(const std::vector<const CellPiece*>& ps, double xc, double yc,
                           bool path_correction, double eps) {
  if (ps.empty()) return 0;
  double txx = 0, txy = 0, tyy = 0;
  for (const CellPiece* p : ps) {
    const double w = std::hypot(p->xb - p->xa, p->yb - p->ya) + eps;
    txx += w * p->tx * p->tx;
    txy += w * p->tx * p->ty;
    tyy += w * p->ty * p->ty;
  }
  const double phi = 0.5 * std::atan2(2 * txy, txx - tyy);
  const double ex = std::cos(phi), ey = std::sin(phi);
  struct Interval {
    double lo, hi, c;
  };
  std::vector<Interval> iv;
  std::vector<double> cuts;
  // Pieces of positive length first; only when there are none (a zero-length corner
  // piece: the staircase steps through the corner cell) give them a tiny extent, so the
  // cell gets the segment's own a C.
  for (const double extend : {0.0, eps}) {
    for (const CellPiece* p : ps) {
      const double ct = std::abs(p->tx * ex + p->ty * ey);
      const double sa = (p->xa - xc) * ex + (p->ya - yc) * ey;
      const double sb = (p->xb - xc) * ex + (p->yb - yc) * ey;
      const double lo = std::min(sa, sb), hi = std::max(std::max(sa, sb), lo + extend * ct);
      if (!(hi > lo)) continue;
      iv.push_back({lo, hi, p->conductivity * ct});
      cuts.push_back(lo);
      cuts.push_back(hi);
    }
    if (!iv.empty()) break;
  }
  if (iv.empty()) return 0;
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  double S = 0, R = 0;
  for (std::size_t m = 0; m + 1 < cuts.size(); ++m) {
    const double a = cuts[m], b = cuts[m + 1];
    if (!(b > a)) continue;
    double c = 0;
    bool covered = false;
    for (const Interval& q : iv)
      if (q.lo <= a && q.hi >= b) {
        c += q.c;
        covered = true;
      }
    if (!covered) continue;  // a gap between pieces that do not quite meet: not charged
    S += b - a;
    if (!(c > 0)) return 0;  // a blocked piece (C = 0) spans this part: no conductance
    R += (b - a) / c;
  }
  if (!(S > 0) || !(R > 0)) return 0;
  const double a = path_correction ? std::abs(ex) + std::abs(ey) : 1.0;
  return a * S / R;
}

double cell_conductance(const std::vector<CellPiece>& pieces, double xc, double yc,
                        bool path_correction, double eps) {
  // Two direction clusters: pieces within 60 degrees of the principal axis of all pieces,
  // and the rest (a crossing fracture); the clusters add in parallel.
  std::vector<const CellPiece*> all;
  for (const CellPiece& p : pieces) all.push_back(&p);
  double txx = 0, txy = 0, tyy = 0;
  for (const CellPiece* p : all) {
    const double w = std::hypot(p->xb - p->xa, p->yb - p->ya) + eps;
    txx += w * p->tx * p->tx;
    txy += w * p->tx * p->ty;
    tyy += w * p->ty * p->ty;
  }
  const double phi = 0.5 * std::atan2(2 * txy, txx - tyy);
  const double ex = std::cos(phi), ey = std::sin(phi);
  std::vector<const CellPiece*> along, across;
  for (const CellPiece* p : all)
    (std::abs(p->tx * ex + p->ty * ey) >= 0.5 ? along : across).push_back(p);
  return cluster_conductance(along, xc, yc, path_correction, eps) +
         cluster_conductance(across, xc, yc, path_correction, eps);
}

}  // namespace

MapResult map_zigzag(const std::vector<Segment>& segments, const GridSpec& g, const Matrix& m,
                     const MapOptions& o) {
  check_inside(segments, g);
  MapResult res;
  res.grid = matrix_grid(g, m);
  res.mapped = segments;
  const int ncol = g.nx * g.ny;
  // Per column (i, j) of the plan: the pieces in it (for the conductance), open volume
  // b l and vertical conductance C l.
  std::vector<std::vector<CellPiece>> in_col(ncol);
  std::vector<double> vsum(ncol, 0), zsum(ncol, 0);
  std::vector<char> hit(ncol, 0);
  const double eps = 1e-9 * std::min(g.dx, g.dy);
  std::vector<std::vector<Piece>> pieces(segments.size());
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const Segment& seg = segments[s];
    const double L = seg.length();
    if (!(L > 0)) continue;
    const double tx = (seg.x1 - seg.x0) / L, ty = (seg.y1 - seg.y0) / L;
    pieces[s] = rasterise(seg, g);
    double along = 0;
    for (const Piece& p : pieces[s]) {
      const int c = p.i + g.nx * p.j;
      const double a0 = along, a1 = std::min(L, along + p.length);
      along = a1;
      in_col[c].push_back({seg.x0 + a0 * tx, seg.y0 + a0 * ty, seg.x0 + a1 * tx, seg.y0 + a1 * ty,
                           tx, ty, seg.conductivity});
      vsum[c] += seg.aperture * p.length;
      zsum[c] += seg.conductivity * p.length;
      hit[c] = 1;
    }
  }
  // Layers the fractures occupy and the height factor that honours the given height.
  const double H = fracture_height(g, o);
  std::vector<int> layers;
  const double zmid = 0.5 * g.nz * g.dz;
  for (int k = 0; k < g.nz; ++k)
    if (std::abs((k + 0.5) * g.dz - zmid) <= 0.5 * H + 1e-12 * g.dz) layers.push_back(k);
  if (layers.empty()) layers.push_back(g.nz / 2);
  const double fh = H / (layers.size() * g.dz);

  flow::Grid& grid = res.grid;
  const double vcell = g.dx * g.dy * g.dz;
  double pv_mapped = 0;
  std::vector<double> gcell(ncol, 0);  // in-plane conductivity of the column per unit height
  for (int c = 0; c < ncol; ++c) {
    if (!hit[c]) continue;
    const int i = c % g.nx, j = c / g.nx;
    gcell[c] = cell_conductance(in_col[c], g.x0 + (i + 0.5) * g.dx, g.y0 + (j + 0.5) * g.dy,
                                o.path_correction, eps) *
               fh;
    for (int k : layers) {
      const int cell = c + ncol * k;
      grid.kx[cell] += gcell[c] / g.dy;
      grid.ky[cell] += gcell[c] / g.dx;
      grid.kz[cell] += zsum[c] * fh / (g.dx * g.dy);
      const double vf = vsum[c] * fh * g.dz;  // open volume in this cell
      const double vb = std::min(vf / o.fracture_porosity, vcell);
      const double phim = grid.porosity[cell];
      const double phi = std::min(1.0, (phim * (vcell - vb) + vf) / vcell);
      grid.porosity[cell] = phi;
      grid.fracture[cell] = 1;
      pv_mapped += phi * vcell - phim * (vcell - vb);
      ++res.fracture_cells;
    }
  }
  // The cap on the fracture cells' permeability (MapOptions::max_permeability). The checks
  // below are of the mapping itself, before the cap.
  for (long cell = 0; cell < grid.cells(); ++cell) {
    if (!grid.fracture[cell]) continue;
    double* k[3] = {&grid.kx[cell], &grid.ky[cell], &grid.kz[cell]};
    bool capped = false;
    for (double* kk : k) {
      res.max_fracture_permeability = std::max(res.max_fracture_permeability, *kk);
      if (o.max_permeability > 0 && *kk > o.max_permeability) {
        *kk = o.max_permeability;
        capped = true;
      }
    }
    res.capped_cells += capped;
  }
  // Conservation checks (mapping.hpp): pore volume, and end-to-end resistance per segment.
  double r_exact = 0, r_mapped = 0;
  for (std::size_t s = 0; s < segments.size(); ++s) {
    const Segment& seg = segments[s];
    const double L = seg.length();
    res.pore_volume += seg.aperture * L * H;
    if (!(L > 0) || !(seg.conductivity > 0)) continue;
    const double a = (std::abs(seg.x1 - seg.x0) + std::abs(seg.y1 - seg.y0)) / L;
    const double re = L / (seg.conductivity * H);
    double rm = 0;
    bool through_blocked = false;
    for (const Piece& p : pieces[s]) {
      const double gc = gcell[p.i + g.nx * p.j];
      if (gc > 0)
        rm += p.length * a / (gc * layers.size() * g.dz);
      else
        through_blocked = true;  // shares a cell with a blocked (C = 0) segment
    }
    if (through_blocked) continue;
    r_exact += re;
    r_mapped += rm;
    res.transmissibility_error_max =
        std::max(res.transmissibility_error_max, std::abs(rm / re - 1));
  }
  res.transmissibility_error = r_exact > 0 ? std::abs(r_mapped - r_exact) / r_exact : 0;
  res.pore_volume_error =
      res.pore_volume > 0 ? std::abs(pv_mapped - res.pore_volume) / res.pore_volume : 0;
  return res;
}

std::vector<Segment> planar_equivalent(const std::vector<Segment>& segments, const GridSpec& g) {
  check_inside(segments, g);
  const std::size_t n = segments.size();
  common::DisjointSets sets(static_cast<int>(n));
  auto find = [&](std::size_t a) {
    return static_cast<std::size_t>(sets.find(static_cast<int>(a)));
  };
  std::map<int, std::size_t> owner;  // column -> a segment in it
  std::vector<std::vector<Piece>> pieces(n);
  for (std::size_t s = 0; s < n; ++s) {
    pieces[s] = rasterise(segments[s], g);
    for (const Piece& p : pieces[s]) {
      const int c = p.i + g.nx * p.j;
      auto it = owner.find(c);
      if (it == owner.end())
        owner[c] = s;
      else
        sets.join(static_cast<int>(s), static_cast<int>(it->second));
    }
  }
  for (std::size_t s = 0; s < n; ++s)
    for (const Piece& p : pieces[s])
      for (int di = -1; di <= 1; ++di)
        for (int dj = -1; dj <= 1; ++dj) {
          const int i = p.i + di, j = p.j + dj;
          if (i < 0 || j < 0 || i >= g.nx || j >= g.ny) continue;
          auto it = owner.find(i + g.nx * j);
          if (it != owner.end()) sets.join(static_cast<int>(s), static_cast<int>(it->second));
        }
  std::map<std::size_t, std::vector<std::size_t>> groups;
  for (std::size_t s = 0; s < n; ++s) groups[find(s)].push_back(s);

  std::vector<Segment> out;
  for (const auto& [root, members] : groups) {
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    double lsum = 0, xc = 0, yc = 0, volume = 0, resistance = 0;
    bool blocked = false;
    for (std::size_t s : members) {
      const Segment& seg = segments[s];
      xmin = std::min({xmin, seg.x0, seg.x1});
      xmax = std::max({xmax, seg.x0, seg.x1});
      ymin = std::min({ymin, seg.y0, seg.y1});
      ymax = std::max({ymax, seg.y0, seg.y1});
      const double L = seg.length();
      lsum += L;
      xc += L * 0.5 * (seg.x0 + seg.x1);
      yc += L * 0.5 * (seg.y0 + seg.y1);
      volume += seg.aperture * L;
      if (L > 0) {
        if (seg.conductivity > 0)
          resistance += L / seg.conductivity;
        else
          blocked = true;
      }
    }
    if (!(lsum > 0)) continue;
    xc /= lsum;
    yc /= lsum;
    Segment p;
    const bool along_x = (xmax - xmin) >= (ymax - ymin);
    const double Lp = along_x ? xmax - xmin : ymax - ymin;
    if (!(Lp > 0)) continue;
    if (along_x) {
      const int j = std::clamp(static_cast<int>(std::floor((yc - g.y0) / g.dy)), 0, g.ny - 1);
      const double y = g.y0 + (j + 0.5) * g.dy;
      // Lp <= the extent of points inside the grid, so the clamped segment stays inside.
      p.x0 = std::clamp(xc - 0.5 * Lp, g.x0, g.x0 + g.nx * g.dx - Lp);
      p.x1 = p.x0 + Lp;
      p.y0 = p.y1 = y;
    } else {
      const int i = std::clamp(static_cast<int>(std::floor((xc - g.x0) / g.dx)), 0, g.nx - 1);
      const double x = g.x0 + (i + 0.5) * g.dx;
      p.y0 = std::clamp(yc - 0.5 * Lp, g.y0, g.y0 + g.ny * g.dy - Lp);
      p.y1 = p.y0 + Lp;
      p.x0 = p.x1 = x;
    }
    p.aperture = volume / Lp;
    p.conductivity = blocked ? 0 : Lp / resistance;
    p.kind = segments[members.front()].kind;
    out.push_back(p);
  }
  return out;
}

}  // namespace mapper
