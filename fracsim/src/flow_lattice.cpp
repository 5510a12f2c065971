// Conjugate flow lattice (DESIGN 3.4): geometry from CGAL's Delaunay triangulation,
// throat conductances, storage, fluid forces, and the backward-Euler pressure solve with
// CHOLMOD.
//
// Factor updates: the matrix is A = S / dt + sum_t G_t e_t e_t^T over free pores (e_t =
// e_a - e_b, or e_a alone when b is fixed). A changed throat is the rank-1 change
// dG e_t e_t^T and a changed storage (fracture volume) the diagonal dS / dt e_k e_k^T, so
// a few changes are cheaper as cholmod_updown on the simplicial LDL' factor than as a
// numeric refactorisation (which reuses the symbolic analysis; the topology never
// changes). Measured (Release, jittered lattice of 99 856 particles = 199 676 pores,
// 299 497 throats; the 2 cores shared with other builds, load ~5): lattice build 0.7-0.85
// s; analysis + first factorisation ~1.0 s; numeric refactorisation, simplicial LDL'
// 0.9-1.1 s, supernodal LL' + conversion to LDL' 1.1-1.4 s (so simplicial is the default);
// rank-1 updates 0.45-0.55 ms per column in batches of 48-3000 columns; solve + residual +
// balance 18-25 ms. Opening one fracture throat costs 3 columns (its conductance, the
// storage of its two pores). Break-even is ~2000 columns at this size and lower on small
// lattices. The default policy updates while the columns are fewer than half that share of
// the unknowns (n / 200, at least 16), else refactors; it does not use measured times, so
// the same scene gives the same bits on any machine and load.
#include "fracsim/flow_lattice.hpp"

#include <fmt/format.h>

#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include "common/error.hpp"

namespace fracsim {
namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<Vb>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;

std::pair<int, int> ordered(int i, int j) {
  return i < j ? std::make_pair(i, j) : std::make_pair(j, i);
}
}  // namespace

// ---------------------------------------------------------------------------------------
// Lattice
// ---------------------------------------------------------------------------------------

FlowLattice::FlowLattice(const Packing& packing, const FlowParams& params)
    : params_(params),
      particles_(static_cast<int>(packing.size())),
      px_(packing.x),
      py_(packing.y) {
  if (particles_ < 3) throw std::invalid_argument("flow lattice: fewer than 3 particles");
  if (!(params.viscosity > 0) || !(params.thickness > 0))
    throw std::invalid_argument("flow lattice: viscosity and thickness must be positive");
  std::vector<std::pair<Kernel::Point_2, int>> pts;
  pts.reserve(packing.size());
  for (int i = 0; i < particles_; ++i)
    pts.emplace_back(Kernel::Point_2(packing.x[i], packing.y[i]), i);
  Delaunay dt;
  dt.insert(pts.begin(), pts.end());
  if (dt.dimension() < 2)
    throw std::invalid_argument("flow lattice: particle centres are collinear");

  // Slivers of the convex hull are no pores: where the discs along a wall have nearly
  // collinear centres (discs of the same radius touching it), the triangulation closes the
  // hull with flat triangles whose outer edge joins discs tens of metres apart (measured: a
  // triangle of area 0.003 m^2 with edges of 12, 41 and 53 m along the bottom wall of a
  // 2 576-disc chapter 3 scene). Its fluid force acts on those lengths, and its tiny volume
  // turns any squeeze into 1e5 MPa: it threw a disc 140 m. A face on the boundary (next to
  // the infinite face or to a face already peeled) whose outer edge is longer than four
  // times the sum of its two discs' radii (a gap of two diameters between them) spans the
  // open space between the packing and the wall, not a void among discs; such faces are
  // peeled until none is left, and their inner edges become the hull. The factor, measured
  // on verification_flow's scenes (k_eff / k of the two linear-flow packings; the erfc
  // error in the interior and in the top and bottom rows): no peeling 1.0078, 1.0069;
  // 1.16%, 7.3%. Factor 2: 0.986, 0.984; 1.95%, 2.3% (it peels triangles of the wall's own
  // discs). Factor 3: 0.995, 0.997; 1.60%, 2.5%. Factor 4: 1.0009, 1.0002; 1.08%, 1.7%.
  // Factor 8: 1.0040, 1.0032; 1.05%, 5.1%.
  std::set<Delaunay::Face_handle> peeled;
  auto outside = [&](Delaunay::Face_handle f) { return dt.is_infinite(f) || peeled.count(f); };
  auto sliver = [&](Delaunay::Face_handle f) {
    for (int c = 0; c < 3; ++c) {
      if (!outside(f->neighbor(c))) continue;
      const int i = f->vertex(f->cw(c))->info(), j = f->vertex(f->ccw(c))->info();
      const double len = std::hypot(packing.x[j] - packing.x[i], packing.y[j] - packing.y[i]);
      if (len > 4 * (packing.r[i] + packing.r[j])) return true;
    }
    return false;
  };
  {
    std::vector<Delaunay::Face_handle> check;
    for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) check.push_back(f);
    while (!check.empty()) {
      const Delaunay::Face_handle f = check.back();
      check.pop_back();
      if (outside(f) || !sliver(f)) continue;
      peeled.insert(f);
      for (int c = 0; c < 3; ++c)
        if (!outside(f->neighbor(c))) check.push_back(f->neighbor(c));
    }
    if (peeled.size() == static_cast<std::size_t>(dt.number_of_faces()))
      throw std::invalid_argument("flow lattice: the particles are too far apart to form pores");
  }

  // Pores in canonical order (sorted particle triples).
  std::vector<std::pair<std::array<int, 3>, Delaunay::Face_handle>> faces;
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    if (peeled.count(f)) continue;
    std::array<int, 3> s{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    std::sort(s.begin(), s.end());
    faces.emplace_back(s, f);
  }
  std::sort(faces.begin(), faces.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  std::map<std::array<int, 3>, int> pore_id;
  pores_.resize(faces.size());
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const auto f = faces[k].second;
    Pore& P = pores_[k];
    for (int c = 0; c < 3; ++c) P.v[c] = f->vertex(c)->info();  // CGAL faces are CCW
    const double x0 = packing.x[P.v[0]], y0 = packing.y[P.v[0]];
    const double x1 = packing.x[P.v[1]], y1 = packing.y[P.v[1]];
    const double x2 = packing.x[P.v[2]], y2 = packing.y[P.v[2]];
    P.cx = (x0 + x1 + x2) / 3;
    P.cy = (y0 + y1 + y2) / 3;
    P.area = 0.5 * ((x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0));
    pore_id[faces[k].first] = static_cast<int>(k);
  }
  auto id_of = [&](Delaunay::Face_handle f) {
    std::array<int, 3> s{f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()};
    std::sort(s.begin(), s.end());
    return pore_id.at(s);
  };

  std::map<std::pair<int, int>, int> bond_of;
  for (std::size_t b = 0; b < packing.bonds.size(); ++b)
    bond_of[ordered(packing.bonds[b].i, packing.bonds[b].j)] = static_cast<int>(b);
  auto bond_index = [&](int i, int j) {
    const auto it = bond_of.find(ordered(i, j));
    return it == bond_of.end() ? -1 : it->second;
  };

  for (auto e = dt.finite_edges_begin(); e != dt.finite_edges_end(); ++e) {
    const auto f = e->first;
    const int idx = e->second;
    const auto g = f->neighbor(idx);
    const auto [i, j] = ordered(f->vertex(f->cw(idx))->info(), f->vertex(f->ccw(idx))->info());
    const double ex = packing.x[j] - packing.x[i], ey = packing.y[j] - packing.y[i];
    const double len = std::hypot(ex, ey);
    double nx = ey / len, ny = -ex / len;
    if (outside(f) && outside(g)) continue;  // between peeled slivers and the outside
    const bool hull_edge = outside(f) || outside(g);
    if (hull_edge) {
      HullEdge h;
      h.pore = id_of(outside(f) ? g : f);
      h.i = i;
      h.j = j;
      h.bond = bond_index(i, j);
      h.length = len;
      const Pore& P = pores_[h.pore];
      if (nx * (packing.x[i] - P.cx) + ny * (packing.y[i] - P.cy) < 0) nx = -nx, ny = -ny;
      h.nx = nx;
      h.ny = ny;
      hull_.push_back(h);
    } else {
      Throat t;
      t.a = id_of(f);
      t.b = id_of(g);
      if (t.a > t.b) std::swap(t.a, t.b);
      t.i = i;
      t.j = j;
      t.bond = bond_index(i, j);
      t.length = len;
      const Pore &A = pores_[t.a], &B = pores_[t.b];
      t.distance = std::hypot(B.cx - A.cx, B.cy - A.cy);
      if (nx * (B.cx - A.cx) + ny * (B.cy - A.cy) < 0) nx = -nx, ny = -ny;
      t.nx = nx;
      t.ny = ny;
      t.cos_normal = (nx * (B.cx - A.cx) + ny * (B.cy - A.cy)) / t.distance;
      throats_.push_back(t);
    }
  }
  auto by_pair = [](const auto& a, const auto& b) {
    return std::make_pair(a.i, a.j) < std::make_pair(b.i, b.j);
  };
  std::sort(throats_.begin(), throats_.end(), by_pair);
  std::sort(hull_.begin(), hull_.end(), by_pair);

  bond_throat_.assign(packing.bonds.size(), -1);
  pore_throats_.assign(pores_.size(), {-1, -1, -1});
  std::vector<int> fill(pores_.size(), 0);
  for (int t = 0; t < throats(); ++t) {
    const Throat& th = throats_[t];
    if (th.bond >= 0) bond_throat_[th.bond] = t;
    pore_throats_[th.a][fill[th.a]++] = t;
    pore_throats_[th.b][fill[th.b]++] = t;
  }
  perm_.assign(throats_.size(), params.permeability);
  aperture_.assign(throats_.size(), 0.0);
  free_ap_.assign(throats_.size(), 0.0);
  open_.assign(throats_.size(), 0);
  frac_len_.resize(throats_.size());
  for (int t = 0; t < throats(); ++t) frac_len_[t] = throats_[t].distance;
  poro_.assign(pores_.size(), params.porosity);
}

int FlowLattice::locate(double x, double y) const {
  int best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (int k = 0; k < pores(); ++k) {
    const Pore& P = pores_[k];
    bool inside = true;
    for (int c = 0; c < 3 && inside; ++c) {
      const int i = P.v[c], j = P.v[(c + 1) % 3];
      inside = (px_[j] - px_[i]) * (y - py_[i]) - (py_[j] - py_[i]) * (x - px_[i]) >= 0;
    }
    if (inside) return k;
    const double d = std::hypot(P.cx - x, P.cy - y);
    if (d < best_d) best_d = d, best = k;
  }
  return best;
}

std::vector<int> FlowLattice::throats_crossing(double x0, double y0, double x1, double y1) const {
  std::vector<std::pair<double, int>> hits;
  const double dx = x1 - x0, dy = y1 - y0;
  for (int t = 0; t < throats(); ++t) {
    const Throat& th = throats_[t];
    const double ax = px_[th.i], ay = py_[th.i], bx = px_[th.j], by = py_[th.j];
    const double ex = bx - ax, ey = by - ay;
    const double den = dx * ey - dy * ex;
    if (den == 0) continue;
    const double s = ((ax - x0) * ey - (ay - y0) * ex) / den;  // along the query segment
    const double u = ((ax - x0) * dy - (ay - y0) * dx) / den;  // along the edge
    if (s < 0 || s > 1 || u < 0 || u > 1) continue;
    hits.emplace_back(s, t);
  }
  std::sort(hits.begin(), hits.end());
  std::vector<int> out;
  for (const auto& h : hits) out.push_back(h.second);
  return out;
}

void FlowLattice::touch(int) {
  ++revision_;
}

void FlowLattice::set_permeability(int t, double k) {
  if (!(k >= 0)) throw std::invalid_argument("flow lattice: negative permeability");
  perm_[t] = k;
  touch(t);
}

void FlowLattice::set_viscosity(double mu) {
  if (!(mu > 0)) throw std::invalid_argument("flow lattice: viscosity must be positive");
  if (mu == params_.viscosity) return;
  params_.viscosity = mu;
  touch(-1);
}

void FlowLattice::set_porosity(int k, double phi) {
  if (!(phi >= 0 && phi <= 1)) throw std::invalid_argument("flow lattice: porosity not in [0, 1]");
  poro_[k] = phi;
  touch(-1);
}

void FlowLattice::set_aperture(int t, double b) {
  aperture_[t] = std::max(0.0, b);
  open_[t] = 1;
  touch(t);
}

void FlowLattice::set_free_aperture(int t, double b) {
  b = std::max(0.0, b);
  if (free_ap_[t] == b) return;
  free_ap_[t] = b;
  if (open_[t]) touch(t);
}

void FlowLattice::close(int t) {
  aperture_[t] = 0;
  open_[t] = 0;
  touch(t);
}

double FlowLattice::hydraulic_aperture(int t) const {
  return open_[t] ? aperture_[t] + params_.residual_aperture : 0.0;
}

void FlowLattice::set_fracture_length(int t, double L) {
  if (!(L > 0)) throw std::invalid_argument("flow lattice: fracture length must be positive");
  if (frac_len_[t] == L) return;
  frac_len_[t] = L;
  touch(t);
}

void FlowLattice::set_fracture_direction(int t, double tx, double ty) {
  const Throat& th = throats_[t];
  const double n = std::hypot(tx, ty);
  const double dx = pores_[th.b].cx - pores_[th.a].cx, dy = pores_[th.b].cy - pores_[th.a].cy;
  set_fracture_length(t, std::max(std::abs(dx * tx + dy * ty) / n, 1e-3 * th.distance));
}

double FlowLattice::conductance(int t) const {
  const Throat& th = throats_[t];
  const double mu = params_.viscosity, h = params_.thickness;
  double g = perm_[t] * th.length * th.cos_normal * h / (mu * th.distance);
  if (open_[t]) {
    const double b = std::max(aperture_[t] + params_.residual_aperture, free_ap_[t]);
    g += b * b * b * h / (12 * mu * frac_len_[t]);
  }
  return g;
}

double FlowLattice::fracture_volume(int k) const {
  double v = 0;
  for (int t : pore_throats_[k])
    if (t >= 0 && open_[t])
      v += 0.5 * (aperture_[t] + params_.residual_aperture) * frac_len_[t] * params_.thickness;
  return v;
}

double FlowLattice::total_fracture_volume() const {
  double v = 0;
  for (int k = 0; k < pores(); ++k) v += fracture_volume(k);
  return v;
}

double FlowLattice::storage(int k) const {
  const double ct = params_.fluid_compressibility + params_.rock_compressibility;
  return matrix_volume(k) * ct + fracture_volume(k) * params_.fluid_compressibility;
}

std::vector<double> FlowLattice::fluid_forces(const std::vector<double>& p) const {
  if (static_cast<int>(p.size()) != pores())
    throw std::invalid_argument("fluid_forces: one pressure per pore expected");
  std::vector<double> f(2 * static_cast<std::size_t>(particles_), 0.0);
  const double h = params_.thickness;
  for (const Throat& th : throats_) {
    const double s = 0.5 * (p[th.a] - p[th.b]) * th.length * h;
    for (int q : {th.i, th.j}) {
      f[2 * q] += s * th.nx;
      f[2 * q + 1] += s * th.ny;
    }
  }
  for (const HullEdge& e : hull_) {
    const double s = 0.5 * p[e.pore] * e.length * h;
    for (int q : {e.i, e.j}) {
      f[2 * q] += s * e.nx;
      f[2 * q + 1] += s * e.ny;
    }
  }
  return f;
}

// ---------------------------------------------------------------------------------------
// Mass balance
// ---------------------------------------------------------------------------------------

double MassBalance::relative_error() const {
  const double scale = std::max({std::abs(injected), std::abs(stored), std::abs(fracture),
                                 std::abs(leaked), std::abs(cavity), throughput, 1e-6 * in_place});
  return scale > 0 ? std::abs(error()) / scale : 0.0;
}

// ---------------------------------------------------------------------------------------
// Solver
// ---------------------------------------------------------------------------------------

struct FlowSolver::Chol {
  cholmod_common c;
  cholmod_sparse* A = nullptr;     // pattern + values of the current matrix (upper)
  cholmod_factor* L = nullptr;     // numeric factor, simplicial LDL' (updatable)
  cholmod_factor* Lsym = nullptr;  // supernodal symbolic analysis, copied per refactorisation
  std::vector<int> pinv;
  std::vector<int> throat_pos;  // position of each throat's off-diagonal in A->x (-1: none)
  std::vector<int> diag_pos;    // position of each column's diagonal in A->x
  Chol() {
    cholmod_start(&c);
    c.supernodal = CHOLMOD_SUPERNODAL;
    c.final_ll = false;
    c.print = 0;
  }
  ~Chol() {
    if (L) cholmod_free_factor(&L, &c);
    if (Lsym) cholmod_free_factor(&Lsym, &c);
    if (A) cholmod_free_sparse(&A, &c);
    cholmod_finish(&c);
  }
};

FlowSolver::FlowSolver(const FlowLattice& lattice, const FlowSolverOptions& options)
    : lat_(&lattice), opt_(options), chol_(std::make_unique<Chol>()) {
  const int n = lattice.pores();
  p_.assign(n, 0.0);
  q_.assign(n, 0.0);
  fixed_.assign(n, 0);
  group_.assign(n, -1);
  vfrac_ref_.resize(n);
  for (int k = 0; k < n; ++k) vfrac_ref_[k] = lattice.fracture_volume(k);
  cavity_.assign(n, 0.0);
  cavitated_.assign(n, 0);
  cavity_c_.assign(n, 0.0);
}

FlowSolver::~FlowSolver() = default;

int FlowSolver::link_pores(const std::vector<int>& pores) {
  if (pores.empty()) throw std::invalid_argument("link_pores: no pores");
  const int g = groups_++;
  for (int k : pores) {
    if (k < 0 || k >= lat_->pores()) throw std::invalid_argument("link_pores: no such pore");
    if (fixed_[k]) throw std::invalid_argument("link_pores: a fixed pore cannot be linked");
    if (group_[k] >= 0) throw std::invalid_argument("link_pores: pore already linked");
    group_[k] = g;
  }
  need_analysis_ = true;
  return g;
}

void FlowSolver::unlink_group(int g) {
  for (int& v : group_)
    if (v == g) v = -1, need_analysis_ = true;
}

std::vector<int> FlowSolver::group_pores(int g) const {
  std::vector<int> out;
  for (int k = 0; k < lat_->pores(); ++k)
    if (group_[k] == g) out.push_back(k);
  return out;
}

void FlowSolver::fix_pressure(int pore, double p) {
  if (group_[pore] >= 0) throw std::invalid_argument("fix_pressure: the pore is linked");
  if (!fixed_[pore]) need_analysis_ = true;
  fixed_[pore] = 1;
  p_[pore] = p;
  cavity_[pore] = 0;  // a fixed pressure is supplied from outside: the pore is full
  if (cavitated_[pore]) cavitated_[pore] = 0, factored_dt_inv_ = -1;
}

void FlowSolver::release_pressure(int pore) {
  if (fixed_[pore]) need_analysis_ = true;
  fixed_[pore] = 0;
}

void FlowSolver::set_injection(int pore, double rate) {
  q_[pore] = rate;
}

void FlowSolver::clear_injections() {
  std::fill(q_.begin(), q_.end(), 0.0);
}

void FlowSolver::set_pressure(const std::vector<double>& p, const std::vector<double>& cavity) {
  if (p.size() != p_.size()) throw std::invalid_argument("set_pressure: one value per pore");
  if (!cavity.empty() && cavity.size() != p_.size())
    throw std::invalid_argument("set_pressure: one cavity volume per pore, or none");
  p_ = p;
  if (cavity.empty())
    std::fill(cavity_.begin(), cavity_.end(), 0.0);
  else
    cavity_ = cavity;
  for (int k = 0; k < lat_->pores(); ++k) vfrac_ref_[k] = lat_->fracture_volume(k);
}

double FlowSolver::total_cavity() const {
  double v = 0;
  for (double c : cavity_) v += c;
  return v;
}

double FlowSolver::throat_flux(int t) const {
  const Throat& th = lat_->throat(t);
  return lat_->conductance(t) * (p_[th.a] - p_[th.b]);
}

double FlowSolver::fixed_inflow(int pore) const {
  double q = 0;
  for (int t : lat_->pore_throats(pore)) {
    if (t < 0) continue;
    const Throat& th = lat_->throat(t);
    const int other = th.a == pore ? th.b : th.a;
    if (!fixed_[other]) q += lat_->conductance(t) * (p_[pore] - p_[other]);
  }
  return q;
}

void FlowSolver::analyse() {
  const FlowLattice& L = *lat_;
  free_index_.assign(L.pores(), -1);
  free_pores_.clear();
  // One unknown per free pore, except that the pores of a group share one (numbered at
  // the group's first pore).
  std::vector<int> group_unknown(groups_, -1);
  unknowns_ = 0;
  for (int k = 0; k < L.pores(); ++k) {
    if (fixed_[k]) continue;
    free_pores_.push_back(k);
    const int g = group_[k];
    if (g < 0) {
      free_index_[k] = unknowns_++;
      continue;
    }
    if (group_unknown[g] < 0) group_unknown[g] = unknowns_++;
    free_index_[k] = group_unknown[g];
  }
  const int n = unknowns_;
  Chol& C = *chol_;
  if (C.L) cholmod_free_factor(&C.L, &C.c);
  if (C.Lsym) cholmod_free_factor(&C.Lsym, &C.c);
  if (C.A) cholmod_free_sparse(&C.A, &C.c);
  if (n == 0) {
    need_analysis_ = false;
    return;
  }
  // Upper-triangular pattern, column by column: the diagonal and every throat between two
  // free pores (row = smaller free index).
  std::vector<std::vector<std::pair<int, int>>> col(n);  // (row, throat or -1)
  for (int j = 0; j < n; ++j) col[j].emplace_back(j, -1);
  for (int t = 0; t < L.throats(); ++t) {
    const int a = free_index_[L.throat(t).a], b = free_index_[L.throat(t).b];
    if (a < 0 || b < 0 || a == b) continue;
    col[std::max(a, b)].emplace_back(std::min(a, b), t);
  }
  // Two throats may join the same pair of unknowns (a pore beside two pores of a group):
  // they share one entry.
  std::size_t nnz = 0;
  for (auto& c : col) {
    std::sort(c.begin(), c.end());
    for (std::size_t k = 0; k < c.size(); ++k) nnz += k == 0 || c[k].first != c[k - 1].first;
  }
  C.A = cholmod_allocate_sparse(n, n, nnz, 1, 1, 1, CHOLMOD_REAL, &C.c);
  int* Ap = static_cast<int*>(C.A->p);
  int* Ai = static_cast<int*>(C.A->i);
  C.throat_pos.assign(L.throats(), -1);
  C.diag_pos.assign(n, -1);
  std::size_t pos = 0;
  for (int j = 0; j < n; ++j) {
    Ap[j] = static_cast<int>(pos);
    for (std::size_t k = 0; k < col[j].size(); ++k) {
      const auto [row, t] = col[j][k];
      if (k > 0 && row == col[j][k - 1].first) {
        C.throat_pos[t] = static_cast<int>(pos - 1);
        continue;
      }
      Ai[pos] = row;
      if (t >= 0) C.throat_pos[t] = static_cast<int>(pos);
      if (t < 0) C.diag_pos[j] = static_cast<int>(pos);
      ++pos;
    }
  }
  Ap[n] = static_cast<int>(pos);
  std::fill_n(static_cast<double*>(C.A->x), nnz, 1.0);
  C.c.supernodal = opt_.supernodal_refactor ? CHOLMOD_SUPERNODAL : CHOLMOD_SIMPLICIAL;
  C.Lsym = cholmod_analyze(C.A, &C.c);
  if (!C.Lsym) throw common::RunError("CHOLMOD analysis of the flow matrix failed");
  need_analysis_ = false;
  factored_dt_inv_ = -1;
}

void FlowSolver::set_stabilization(const std::vector<double>& c, const std::vector<double>& p_ref) {
  const std::size_t n = static_cast<std::size_t>(lat_->pores());
  if (c.size() != n || p_ref.size() != n)
    throw std::invalid_argument("set_stabilization: one compliance and pressure per pore");
  for (double v : c)
    if (!(v >= 0) || !std::isfinite(v))
      throw std::invalid_argument("set_stabilization: compliances must be finite and >= 0");
  if (c != stab_c_) stab_changed_ = true;
  stab_c_ = c;
  stab_ref_ = p_ref;
}

void FlowSolver::clear_stabilization() {
  if (!stab_c_.empty()) stab_changed_ = true;
  stab_c_.clear();
  stab_ref_.clear();
}

double FlowSolver::matrix_storage(int k) const {
  return lat_->storage(k) + (stab_c_.empty() ? 0.0 : stab_c_[k]) +
         (cavitated_[k] ? cavity_c_[k] : 0.0);
}

double FlowSolver::cavity_change(int k, double pk) const {
  return cavitated_[k] ? cavity_c_[k] * (lat_->params().cavitation_pressure - pk) : -cavity_[k];
}

// The cavitated set as a complementarity problem (cavity >= 0, p >= p_cav, one of them at
// its bound), solved by active sets: a cavitated pore whose cavity would go negative has
// been refilled and is released; a saturated pore pulled below p_cav cavitates. The matrix
// is an M-matrix, so the answer is unique and the set settles in a few solves. A cavitated
// pore takes a compliance kCavityStiffness times its own storage and conductances x dt, so
// it holds p_cav to about 1e-6 of the step's pressure change there; the balance counts the
// cavity that compliance gives exactly. Returns whether the set changed.
bool FlowSolver::update_cavitation(const std::vector<double>& p, double dt) {
  constexpr double kCavityStiffness = 1e6;
  const FlowLattice& L = *lat_;
  const double pc = L.params().cavitation_pressure;
  const double below = 1e-9 * std::max(std::abs(pc), 1e6);  // round-off, not cavitation
  bool changed = false;
  for (int k : free_pores_) {
    if (group_[k] >= 0) continue;  // a wellbore's pores are fed by the pump
    if (cavitated_[k]) {
      if (cavity_[k] + cavity_change(k, p[k]) < 0) {
        cavitated_[k] = 0;
        changed = true;
        // Taking the compliance out again would be a downdate by about 1e6 times what
        // stays: refactor instead (cancellation; measured: a non-finite pressure after
        // such downdates in a 10 303-disc two-cluster run).
        factored_dt_inv_ = -1;
      }
    } else if (p[k] < pc - below) {
      double g = 0;
      for (int t : L.pore_throats(k))
        if (t >= 0) g += L.conductance(t);
      cavity_c_[k] = kCavityStiffness * (matrix_storage(k) + dt * g);
      cavitated_[k] = 1;
      changed = true;
    }
  }
  if (changed) stab_changed_ = true;  // storage changed: update or refactor
  return changed;
}

void FlowSolver::factorize(double dt_inv) {
  const FlowLattice& L = *lat_;
  Chol& C = *chol_;
  const int n = unknowns_;
  double* Ax = static_cast<double*>(C.A->x);
  const int* Ap = static_cast<const int*>(C.A->p);
  std::fill_n(Ax, Ap[n], 0.0);
  factored_g_.resize(L.throats() + L.pores());
  for (int k : free_pores_) {
    factored_g_[L.throats() + k] = matrix_storage(k);
    Ax[C.diag_pos[free_index_[k]]] += dt_inv * matrix_storage(k);
  }
  for (int t = 0; t < L.throats(); ++t) {
    const Throat& th = L.throat(t);
    const double g = L.conductance(t);
    factored_g_[t] = g;
    const int a = free_index_[th.a], b = free_index_[th.b];
    if (a >= 0 && a == b) continue;  // inside a group: no flux between equal pressures
    if (a >= 0) Ax[C.diag_pos[a]] += g;
    if (b >= 0) Ax[C.diag_pos[b]] += g;
    if (a >= 0 && b >= 0) Ax[C.throat_pos[t]] -= g;
  }
  if (C.L) cholmod_free_factor(&C.L, &C.c);
  C.L = cholmod_copy_factor(C.Lsym, &C.c);
  cholmod_factorize(C.A, C.L, &C.c);
  const bool ok = C.c.status == CHOLMOD_OK && C.L->minor >= C.L->n;
  // cholmod_updown needs a simplicial LDL' factor.
  if (ok && opt_.max_rank1_updates != 0 && (C.L->is_super || C.L->is_ll))
    cholmod_change_factor(CHOLMOD_REAL, false, false, true, true, C.L, &C.c);
  if (!ok || C.c.status != CHOLMOD_OK) {
    // Say where: the unknown at which elimination broke down (L->minor, in the fill-reducing
    // order), its pores and what the matrix holds there, and any non-finite entry.
    std::string where;
    int bad_entries = 0;
    for (int q = 0; q < Ap[n]; ++q) bad_entries += !std::isfinite(Ax[q]);
    if (C.L->minor < C.L->n) {
      const int unknown = static_cast<const int*>(C.L->Perm)[C.L->minor];
      double gsum = 0, gmax = 0, smin = std::numeric_limits<double>::infinity();
      int count = 0;
      double x = 0, y = 0;
      for (int k : free_pores_)
        if (free_index_[k] == unknown) {
          ++count;
          x = L.pore(k).cx;
          y = L.pore(k).cy;
          smin = std::min(smin, L.storage(k));
          for (int t : L.pore_throats(k))
            if (t >= 0) {
              gsum += L.conductance(t);
              gmax = std::max(gmax, L.conductance(t));
            }
        }
      where = fmt::format(
          "; elimination broke down at unknown {} of {} ({} pore(s), e.g. at ({:.4g}, {:.4g}) "
          "m; diagonal {:.3g}, storage/dt {:.3g}, throat conductances sum {:.3g} max {:.3g})",
          unknown, n, count, x, y, Ax[C.diag_pos[unknown]], dt_inv * smin, gsum, gmax);
    }
    throw common::RunError(fmt::format(
        "flow matrix is not positive definite (CHOLMOD status {}){}{}", C.c.status, where,
        bad_entries ? fmt::format("; {} matrix entries are not finite", bad_entries)
                    : std::string("; every entry is finite: a pore with no storage and no "
                                  "conductance to a fixed pressure, or round-off from a "
                                  "conductance contrast")));
  }
  const int* perm = static_cast<const int*>(C.L->Perm);
  C.pinv.assign(n, 0);
  for (int k = 0; k < n; ++k) C.pinv[perm[k]] = k;
  factored_dt_inv_ = dt_inv;
  factored_revision_ = L.revision();
  stab_changed_ = false;
  stale_ = 0;
}

// Applies the conductance and storage changes since the last factorisation as rank-1
// updates/downdates; returns their number, or -1 when a refactorisation is due instead.
int FlowSolver::update_factor(double dt_inv) {
  const FlowLattice& L = *lat_;
  Chol& C = *chol_;
  struct Col {
    int r0, r1;  // permuted rows (r1 = -1 for a single entry)
    double v0, v1;
  };
  std::vector<Col> up, down;
  std::vector<std::pair<int, double>> changes;  // (slot, new value)
  auto add = [&](int a, int b, double dg) {
    const double s = std::sqrt(std::abs(dg));
    Col c{C.pinv[a], b >= 0 ? C.pinv[b] : -1, s, -s};
    if (c.r1 >= 0 && c.r1 < c.r0) std::swap(c.r0, c.r1), std::swap(c.v0, c.v1);
    (dg > 0 ? up : down).push_back(c);
  };
  // Left out (stale) when within the tolerance of the factored value; the solve's
  // refinement makes up for it (FlowSolverOptions::stale_tolerance).
  const double tol = opt_.stale_tolerance;
  auto small = [tol](double v, double f) { return tol > 0 && std::abs(v - f) <= tol * f; };
  int skipped = 0;
  for (int t = 0; t < L.throats(); ++t) {
    const double g = L.conductance(t);
    if (g == factored_g_[t]) continue;
    if (small(g, factored_g_[t])) {
      ++skipped;
      continue;
    }
    const Throat& th = L.throat(t);
    const int a = free_index_[th.a], b = free_index_[th.b];
    changes.emplace_back(t, g);
    if ((a < 0 && b < 0) || a == b) continue;
    add(a >= 0 ? a : b, a >= 0 ? b : -1, g - factored_g_[t]);
  }
  for (int k : free_pores_) {
    const double s = matrix_storage(k);
    const int slot = L.throats() + k;
    if (s == factored_g_[slot]) continue;
    if (small(s, factored_g_[slot])) {
      ++skipped;
      continue;
    }
    changes.emplace_back(slot, s);
    add(free_index_[k], -1, dt_inv * (s - factored_g_[slot]));
  }
  const double cols = static_cast<double>(up.size() + down.size());
  // Adaptive: a fixed share of the unknowns (half the break-even measured above, n / 100 at
  // 2e5 pores), not the measured times, which would make the choice, and the last bits of
  // the result, depend on the machine's load (same seed, same result).
  const double adaptive_limit = std::max(16.0, 0.005 * static_cast<double>(unknowns_));
  if (opt_.max_rank1_updates >= 0 ? cols > opt_.max_rank1_updates : cols > adaptive_limit)
    return -1;
  const std::size_t n = unknowns_;
  for (int pass = 0; pass < 2; ++pass) {
    const auto& cols = pass == 0 ? up : down;
    if (cols.empty()) continue;
    cholmod_sparse* W =
        cholmod_allocate_sparse(n, cols.size(), 2 * cols.size(), 1, 1, 0, CHOLMOD_REAL, &C.c);
    int* wp = static_cast<int*>(W->p);
    int* wi = static_cast<int*>(W->i);
    double* wx = static_cast<double*>(W->x);
    int pos = 0;
    for (std::size_t j = 0; j < cols.size(); ++j) {
      wp[j] = pos;
      wi[pos] = cols[j].r0;
      wx[pos++] = cols[j].v0;
      if (cols[j].r1 >= 0) {
        wi[pos] = cols[j].r1;
        wx[pos++] = cols[j].v1;
      }
    }
    wp[cols.size()] = pos;
    const int ok = cholmod_updown(pass == 0, W, C.L, &C.c);
    cholmod_free_sparse(&W, &C.c);
    if (!ok || C.c.status != CHOLMOD_OK) return -1;  // e.g. lost definiteness: refactor
  }
  for (const auto& [slot, v] : changes) factored_g_[slot] = v;
  factored_revision_ = L.revision();
  stab_changed_ = false;
  stale_ = skipped;
  return static_cast<int>(cols);
}

// Mass residual (m^3/s) of every free pore at pressures p: sources - accumulation -
// fracture filling - net outflow. dt = 0 means steady.
void FlowSolver::residual(double dt, const std::vector<double>& p, std::vector<double>& r) const {
  const FlowLattice& L = *lat_;
  r.assign(unknowns_, 0.0);
  const bool cavitation = L.params().cavitation;
  for (int k : free_pores_) {
    const int j = free_index_[k];
    r[j] += q_[k];
    if (dt > 0) {
      r[j] -= (L.storage(k) * (p[k] - p_[k]) + (L.fracture_volume(k) - vfrac_ref_[k])) / dt;
      if (!stab_c_.empty()) r[j] -= stab_c_[k] * (p[k] - stab_ref_[k]) / dt;
      if (cavitation) r[j] += cavity_change(k, p[k]) / dt;
    }
  }
  for (int t = 0; t < L.throats(); ++t) {
    const Throat& th = L.throat(t);
    const int a = free_index_[th.a], b = free_index_[th.b];
    if ((a < 0 && b < 0) || a == b) continue;
    const double f = L.conductance(t) * (p[th.a] - p[th.b]);
    if (a >= 0) r[a] -= f;
    if (b >= 0) r[b] += f;
  }
}

StepStats FlowSolver::step(double dt) {
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument("flow step: dt must be > 0");
  return solve(dt);
}

StepStats FlowSolver::steady() {
  // Without storage every connected region (throats of positive conductance) needs a fixed
  // pore, else the pressure is undetermined; the factorisation may not notice (round-off
  // pivots), so check the graph.
  const FlowLattice& L = *lat_;
  std::vector<char> seen(fixed_.begin(), fixed_.end());
  std::vector<int> stack;
  for (int k = 0; k < L.pores(); ++k)
    if (fixed_[k]) stack.push_back(k);
  while (!stack.empty()) {
    const int k = stack.back();
    stack.pop_back();
    for (int t : L.pore_throats(k)) {
      if (t < 0 || !(L.conductance(t) > 0)) continue;
      const int o = L.throat(t).a == k ? L.throat(t).b : L.throat(t).a;
      if (!seen[o]) seen[o] = 1, stack.push_back(o);
    }
    if (group_[k] >= 0)
      for (int o : group_pores(group_[k]))
        if (!seen[o]) seen[o] = 1, stack.push_back(o);
  }
  const long cut_off = std::count(seen.begin(), seen.end(), 0);
  if (cut_off > 0)
    throw common::RunError("steady flow: " + std::to_string(cut_off) +
                           " pores are not connected to a fixed pressure");
  return solve(0.0);
}

StepStats FlowSolver::solve(double dt) {
  const FlowLattice& L = *lat_;
  StepStats st;
  if (need_analysis_) analyse();
  const double dt_inv = dt > 0 ? 1 / dt : 0.0;
  const int n = unknowns_;
  const bool cavitation = L.params().cavitation && dt > 0;
  for (int k = 0; k < L.pores(); ++k)
    if (cavitated_[k] && (!cavitation || group_[k] >= 0)) {
      // Linked to a wellbore since (or no cavitation): the pump refills its cavity, which
      // the step counts as refill (cavity_change); its compliance leaves the matrix.
      cavitated_[k] = 0;
      factored_dt_inv_ = -1;
    }
  std::vector<double> p = p_;  // fixed pores already hold their new values
  if (groups_ > 0) {
    // The iterate starts with one pressure per group (the storage-weighted mean of p^n; the
    // increments are then common to the group). p^n itself stays per pore in the storage
    // term, so newly linked pores at different pressures still balance.
    std::vector<double> sp(groups_, 0.0), sw(groups_, 0.0), pm(groups_, 0.0);
    std::vector<int> count(groups_, 0);
    for (int k : free_pores_)
      if (group_[k] >= 0) {
        sp[group_[k]] += L.storage(k) * p_[k];
        sw[group_[k]] += L.storage(k);
        pm[group_[k]] += p_[k];
        ++count[group_[k]];
      }
    for (int k : free_pores_)
      if (const int g = group_[k]; g >= 0) p[k] = sw[g] > 0 ? sp[g] / sw[g] : pm[g] / count[g];
  }
  // Mass balance of the step, each term from its own definition (volumes; rates when
  // steady).
  auto balance_of = [&](const std::vector<double>& pr) {
    const double tau = dt > 0 ? dt : 1.0;
    MassBalance mb;
    for (int k : free_pores_) {
      mb.injected += q_[k] * tau;
      if (dt > 0) {
        mb.stored += L.storage(k) * (pr[k] - p_[k]);
        mb.fracture += L.fracture_volume(k) - vfrac_ref_[k];
        if (!stab_c_.empty()) mb.fracture += stab_c_[k] * (pr[k] - stab_ref_[k]);
        if (cavitation) mb.cavity += cavity_change(k, pr[k]);
      }
    }
    for (int t = 0; t < L.throats(); ++t) {
      const Throat& th = L.throat(t);
      const bool fa = fixed_[th.a], fb = fixed_[th.b];
      if (fa == fb) continue;
      const double f = L.conductance(t) * (pr[th.a] - pr[th.b]) * tau;  // a -> b
      mb.leaked += fb ? f : -f;
      mb.throughput += std::abs(f);
    }
    for (int k = 0; k < L.pores(); ++k) mb.in_place += L.storage(k) * std::abs(pr[k]);
    mb.in_place += L.total_fracture_volume();
    if (cavitation) mb.in_place -= total_cavity() + mb.cavity;
    return mb;
  };
  auto linear_solve = [&] {
    const std::vector<double> p_in = p;
    bool fresh = false;  // factored from scratch in this solve
    if (factored_dt_inv_ != dt_inv) {
      factorize(dt_inv);
      st.refactored = fresh = true;
    } else if (factored_revision_ != L.revision() || stab_changed_) {
      const int u = update_factor(dt_inv);
      if (u < 0) {
        factorize(dt_inv);
        st.refactored = fresh = true;
      } else {
        st.rank1_updates += u;
      }
    }
    st.stale_entries = stale_;
    Chol& C = *chol_;
    std::vector<double> r;
    cholmod_dense* B = cholmod_allocate_dense(n, 1, n, CHOLMOD_REAL, &C.c);
    double* bx = static_cast<double*>(B->x);
    double q_scale = 0;
    for (int k : free_pores_) q_scale = std::max(q_scale, std::abs(q_[k]));
    const std::vector<double> p0 = stale_ > 0 ? p : std::vector<double>();  // for a fallback
    // Newton on a linear system: the first solve gives the increment from p^n, the
    // following ones refine it against the residual evaluated in flux form. Returns whether
    // it stopped at round-off or stagnation (not for want of steps) and how far it got.
    auto refine = [&](int steps, double& rel) {
      double last = 0, scale = q_scale;
      for (int it = 0; it <= steps; ++it) {
        residual(dt, p, r);
        double rmax = 0;
        for (double v : r) rmax = std::max(rmax, std::abs(v));
        if (it == 0) {
          scale = std::max(scale, rmax);
        } else if (rmax <= 1e-15 * scale || rmax > 0.5 * last) {
          rel = scale > 0 ? std::min(rmax, last) / scale : 0.0;
          return true;  // at round-off, or no longer improving
        }
        last = rmax;
        if (it > 0) ++st.refinements;
        std::copy(r.begin(), r.end(), bx);
        cholmod_dense* X = cholmod_solve(CHOLMOD_A, C.L, B, &C.c);
        if (!X) throw common::RunError("CHOLMOD solve of the flow matrix failed");
        const double* xx = static_cast<const double*>(X->x);
        for (int k : free_pores_) p[k] += xx[free_index_[k]];
        cholmod_free_dense(&X, &C.c);
      }
      rel = 1;
      return false;
    };
    double rel = 0;
    // The exact factor too refines on when the step's balance is not yet at round-off
    // (measured: 5e-9 in a block shattered by 1000 s steps, conductances 1e12 apart).
    auto refine_exact = [&] {
      if (!refine(opt_.refinement_steps, rel) || balance_of(p).relative_error() > 1e-10) {
        ++st.extra_refinement;
        refine(20, rel);
      }
    };
    if (stale_ == 0) {
      refine_exact();
    } else if (!refine(std::max(opt_.refinement_steps, 40), rel) || rel > 1e-8 ||
               balance_of(p).relative_error() > 1e-9) {
      // The stale factor stagnated above 1e-8 of the flux scale, ran out of solves
      // (measured: 6 of 1 270 passes on the six-cluster scene at 10 303 discs) or left
      // the step's mass balance above 1e-9: exact factor, from the start. The residual
      // test alone is not enough: its scale is the largest first residual, often the new
      // fracture volume over dt, far above the pump rate, and the balance sums the
      // residuals of every pore (measured: 2.7e-7 on a sequential-stage block whose burst
      // broke 500 bonds, 1e-11 with the exact factor).
      st.stale_fallback = true;
      factorize(dt_inv);
      st.refactored = fresh = true;
      st.stale_entries = 0;
      p = p0;
      refine_exact();
    }
    if (!fresh && std::any_of(p.begin(), p.end(), [](double v) { return !std::isfinite(v); })) {
      // An updated factor that lost its accuracy (e.g. many large updates and downdates):
      // the same solve from a fresh factorisation.
      ++st.update_fallbacks;
      factorize(dt_inv);
      st.refactored = true;
      st.stale_entries = 0;
      p = p_in;
      refine_exact();
    }
    cholmod_free_dense(&B, &C.c);
  };
  if (n > 0) {
    // FlowParams::cavitation: solve, update the cavitated set, solve again while it changes.
    constexpr int kMaxCavitationSolves = 30;
    for (int solves = 1;; ++solves) {
      linear_solve();
      if (!cavitation) break;
      st.cavitation_solves = solves;
      if (!update_cavitation(p, dt)) break;
      if (solves + 1 >= kMaxCavitationSolves) {
        // Not settled: one last solve with the set as it stands, so that pressures, set and
        // balance agree (a pore may end slightly off its bound).
        linear_solve();
        st.cavitation_solves = solves + 1;
        st.cavitation_settled = false;
        break;
      }
    }
  }
  for (double v : p)
    if (!std::isfinite(v)) throw common::RunError("flow solve produced a non-finite pressure");

  const MassBalance mb = balance_of(p);
  st.balance = mb;
  total_.injected += mb.injected;
  total_.stored += mb.stored;
  total_.fracture += mb.fracture;
  total_.leaked += mb.leaked;
  total_.cavity += mb.cavity;
  total_.throughput += mb.throughput;
  total_.in_place = mb.in_place;
  if (cavitation) {
    for (int k : free_pores_) cavity_[k] += cavity_change(k, p[k]);
    st.cavitated_pores = static_cast<int>(std::count(cavitated_.begin(), cavitated_.end(), 1));
  }
  p_ = p;
  for (int k = 0; k < L.pores(); ++k) vfrac_ref_[k] = L.fracture_volume(k);
  return st;
}

}  // namespace fracsim
