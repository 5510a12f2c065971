// Built-in single-phase forward model: assembly, CHOLMOD factor cache, refined solves,
// Peaceman wells, per-step mass balance.
#include "flow/builtin.hpp"

#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "common/error.hpp"

namespace flow {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

[[noreturn]] void bad(const std::string& key, const std::string& what) {
  throw common::InputError(common::Location{}, key, what);
}

void validate_fluid(const Fluid& f) {
  if (!(std::isfinite(f.viscosity) && f.viscosity > 0))
    bad("fluid.viscosity", "must be finite and > 0 (Pa s), got " + num(f.viscosity));
  if (!(std::isfinite(f.total_compressibility) && f.total_compressibility > 0))
    bad("fluid.total_compressibility",
        "must be finite and > 0 (1/Pa), got " + num(f.total_compressibility));
  if (!std::isfinite(f.reference_pressure)) bad("fluid.reference_pressure", "must be finite (Pa)");
}

}  // namespace

// ---- kernels ----------------------------------------------------------------------------

double harmonic_transmissibility(double k1, double d1, double k2, double d2, double area) {
  if (k1 <= 0 || k2 <= 0) return 0.0;
  return area / (d1 / k1 + d2 / k2);
}

double face_transmissibility(const Grid& g, int c, int axis) {
  switch (axis) {
    case 0:
      return harmonic_transmissibility(g.kx[c], 0.5 * g.dx, g.kx[c + 1], 0.5 * g.dx, g.dy * g.dz);
    case 1:
      return harmonic_transmissibility(g.ky[c], 0.5 * g.dy, g.ky[c + g.nx], 0.5 * g.dy,
                                       g.dx * g.dz);
    case 2: {
      const int nb = c + g.nx * g.ny;
      return harmonic_transmissibility(g.kz[c], 0.5 * g.dz, g.kz[nb], 0.5 * g.dz, g.dx * g.dy);
    }
    default:
      throw std::invalid_argument("face_transmissibility: axis must be 0, 1 or 2");
  }
}

double peaceman_radius(double kx, double ky, double dx, double dy) {
  if (!(kx > 0 && ky > 0))
    throw std::invalid_argument("peaceman_radius: kx and ky must be > 0, got " + num(kx) + ", " +
                                num(ky));
  const double a = std::sqrt(ky / kx), b = std::sqrt(kx / ky);
  return 0.28 * std::sqrt(a * dx * dx + b * dy * dy) / (std::sqrt(a) + std::sqrt(b));
}

double peaceman_well_index(double kx, double ky, double dx, double dy, double dz, double rw,
                           double skin, double mu) {
  if (!(rw > 0)) throw std::invalid_argument("peaceman_well_index: well radius must be > 0");
  const double req = peaceman_radius(kx, ky, dx, dy);
  const double denom = std::log(req / rw) + skin;
  if (!(denom > 0))
    throw std::invalid_argument("peaceman_well_index: ln(r_eq / r_w) + skin = " + num(denom) +
                                " is not > 0 (r_eq = " + num(req) + " m, r_w = " + num(rw) +
                                " m, skin = " + num(skin) + ")");
  return 2 * kPi * std::sqrt(kx * ky) * dz / (mu * denom);
}

// ---- model ------------------------------------------------------------------------------

struct BuiltinModel::Impl {
  Grid grid;
  Fluid fluid;
  std::vector<Well> wells;
  BuiltinOptions opt;
  State state;
  BuiltinStats stats;
  common::PhaseTimer timer;

  int n = 0;  // cells
  int m = 0;  // wells; unknowns are the n cells then one flowing pressure per well
  struct Face {
    int a, b;  // cells, a < b
    double t;  // T / mu (m^3/(Pa s))
    int pos;   // position of the off-diagonal in A->x
  };
  std::vector<Face> faces;
  std::vector<double> storage;               // V phi c_t per cell (m^3/Pa)
  std::vector<std::vector<int>> comp_cell;   // [well][completion] cell index
  std::vector<std::vector<double>> comp_wi;  // [well][completion] WI (m^3/(Pa s))
  std::vector<std::vector<int>> comp_pos;    // [well][completion] position in A->x
  std::vector<int> diag_pos;                 // per unknown

  cholmod_common cc;
  cholmod_sparse* A = nullptr;
  cholmod_factor* L = nullptr;
  bool factored = false;
  double factored_dt = 0;
  std::vector<WellControl> factored_modes;

  Impl(Grid g, Fluid f, std::vector<Well> w, BuiltinOptions o)
      : grid(std::move(g)), fluid(f), wells(std::move(w)), opt(o) {
    cholmod_start(&cc);
    cc.print = 0;
  }
  ~Impl() {
    if (L) cholmod_free_factor(&L, &cc);
    if (A) cholmod_free_sparse(&A, &cc);
    cholmod_finish(&cc);
  }

  void setup();
  void validate_wells();
  void analyse();
  void factorize(double dt);
  void residual(const std::vector<double>& p, const std::vector<double>& pw,
                const std::vector<double>& p_old, double dt, std::vector<double>& r) const;
  void fill_well_pressures_from_cells();
  void balance(const std::vector<double>& p, const std::vector<double>& pw,
               const std::vector<double>& p_old, double dt, StepReport& rep) const;
  StepReport step(double dt);
};

void BuiltinModel::Impl::validate_wells() {
  std::set<std::string> names;
  comp_cell.assign(m, {});
  comp_wi.assign(m, {});
  for (int w = 0; w < m; ++w) {
    const Well& well = wells[w];
    const std::string key = "wells[" + std::to_string(w) + "]";
    const std::string who = "well '" + well.name + "': ";
    if (well.name.empty()) bad(key + ".name", "a well needs a name");
    if (!names.insert(well.name).second) bad(key + ".name", who + "duplicate well name");
    if (well.completions.empty())
      bad(key + ".completions", who + "needs at least one completed cell");
    if (!std::isfinite(well.target))
      bad(key + ".target", who + "target must be finite, got " + num(well.target));
    if (!std::isfinite(well.skin)) bad(key + ".skin", who + "skin must be finite");
    std::set<int> cells;
    for (std::size_t q = 0; q < well.completions.size(); ++q) {
      const Completion& cp = well.completions[q];
      const std::string ck = key + ".completions[" + std::to_string(q) + "]";
      const std::string where = "(" + std::to_string(cp.i) + ", " + std::to_string(cp.j) + ", " +
                                std::to_string(cp.k) + ")";
      if (!grid.contains(cp.i, cp.j, cp.k))
        bad(ck, who + "cell " + where + " is outside the " + std::to_string(grid.nx) + " x " +
                    std::to_string(grid.ny) + " x " + std::to_string(grid.nz) + " grid");
      const int c = grid.index(cp.i, cp.j, cp.k);
      if (!cells.insert(c).second) bad(ck, who + "cell " + where + " is completed twice");
      double wi = cp.well_index;
      if (!(std::isfinite(wi) && wi >= 0))
        bad(ck + ".well_index", who + "must be finite and >= 0 (0: Peaceman), got " + num(wi));
      if (wi == 0) {
        if (!(std::isfinite(well.radius) && well.radius > 0))
          bad(key + ".radius", who + "well radius must be > 0 (m), got " + num(well.radius));
        if (!(grid.kx[c] > 0 && grid.ky[c] > 0))
          bad(ck, who + "cell " + where +
                      " has zero horizontal permeability: Peaceman's index is undefined; give "
                      "well_index");
        try {
          wi = peaceman_well_index(grid.kx[c], grid.ky[c], grid.dx, grid.dy, grid.dz, well.radius,
                                   well.skin, fluid.viscosity);
        } catch (const std::invalid_argument& e) {
          bad(ck, who + e.what());
        }
      }
      if (!(wi > 0)) bad(ck, who + "well index is zero");
      comp_cell[w].push_back(c);
      comp_wi[w].push_back(wi);
    }
  }
}

void BuiltinModel::Impl::setup() {
  grid.validate();
  validate_fluid(fluid);
  n = static_cast<int>(grid.cells());
  m = static_cast<int>(wells.size());
  validate_wells();
  const double mu = fluid.viscosity;
  storage.resize(n);
  for (int c = 0; c < n; ++c)
    storage[c] = grid.cell_volume() * grid.porosity[c] * fluid.total_compressibility;
  faces.clear();
  faces.reserve(3 * static_cast<std::size_t>(n));
  // Faces in the order their off-diagonals sit in the upper-triangular columns (see
  // analyse()): for column b, rows b - nx ny, b - nx, b - 1.
  for (int c = 0; c < n; ++c) {
    const int i = c % grid.nx, j = (c / grid.nx) % grid.ny, k = c / (grid.nx * grid.ny);
    if (k > 0) {
      const int a = c - grid.nx * grid.ny;
      faces.push_back({a, c, face_transmissibility(grid, a, 2) / mu, -1});
    }
    if (j > 0) {
      const int a = c - grid.nx;
      faces.push_back({a, c, face_transmissibility(grid, a, 1) / mu, -1});
    }
    if (i > 0) faces.push_back({c - 1, c, face_transmissibility(grid, c - 1, 0) / mu, -1});
  }
  state.time = 0;
  state.pressure.assign(n, fluid.reference_pressure);
  state.well_pressure.assign(m, fluid.reference_pressure);
  fill_well_pressures_from_cells();
  analyse();
}

void BuiltinModel::Impl::fill_well_pressures_from_cells() {
  state.well_pressure.resize(m);
  for (int w = 0; w < m; ++w) {
    if (wells[w].control == WellControl::kBhp) {
      state.well_pressure[w] = wells[w].target;
      continue;
    }
    // The flowing pressure that delivers the target rate from the current cell pressures.
    double s = 0, sp = 0;
    for (std::size_t q = 0; q < comp_cell[w].size(); ++q) {
      s += comp_wi[w][q];
      sp += comp_wi[w][q] * state.pressure[comp_cell[w][q]];
    }
    state.well_pressure[w] = (sp + wells[w].target) / s;
  }
}

void BuiltinModel::Impl::analyse() {
  auto scope = timer.scope("analyse");
  const int N = n + m;
  std::size_t nnz = static_cast<std::size_t>(N) + faces.size();
  for (int w = 0; w < m; ++w) nnz += comp_cell[w].size();
  A = cholmod_allocate_sparse(N, N, nnz, 1, 1, 1, CHOLMOD_REAL, &cc);
  if (!A) throw common::RunError("CHOLMOD: cannot allocate the flow matrix");
  int* Ap = static_cast<int*>(A->p);
  int* Ai = static_cast<int*>(A->i);
  diag_pos.assign(N, -1);
  std::size_t pos = 0, f = 0;
  for (int c = 0; c < n; ++c) {
    Ap[c] = static_cast<int>(pos);
    for (; f < faces.size() && faces[f].b == c; ++f) {
      Ai[pos] = faces[f].a;
      faces[f].pos = static_cast<int>(pos++);
    }
    Ai[pos] = c;
    diag_pos[c] = static_cast<int>(pos++);
  }
  comp_pos.assign(m, {});
  for (int w = 0; w < m; ++w) {
    const int col = n + w;
    Ap[col] = static_cast<int>(pos);
    std::vector<std::size_t> order(comp_cell[w].size());
    for (std::size_t q = 0; q < order.size(); ++q) order[q] = q;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return comp_cell[w][a] < comp_cell[w][b]; });
    comp_pos[w].assign(order.size(), -1);
    for (std::size_t q : order) {
      Ai[pos] = comp_cell[w][q];
      comp_pos[w][q] = static_cast<int>(pos++);
    }
    Ai[pos] = col;
    diag_pos[col] = static_cast<int>(pos++);
  }
  Ap[N] = static_cast<int>(pos);
  std::fill_n(static_cast<double*>(A->x), nnz, 0.0);
  for (int u = 0; u < N; ++u) static_cast<double*>(A->x)[diag_pos[u]] = 1.0;
  L = cholmod_analyze(A, &cc);
  if (!L || cc.status != CHOLMOD_OK)
    throw common::RunError("CHOLMOD analysis of the flow matrix failed");
  ++stats.analyses;
}

void BuiltinModel::Impl::factorize(double dt) {
  {
    auto scope = timer.scope("assemble");
    double* x = static_cast<double*>(A->x);
    std::fill_n(x, static_cast<int*>(A->p)[n + m], 0.0);
    for (int c = 0; c < n; ++c) x[diag_pos[c]] = storage[c] / dt;
    for (const Face& fc : faces) {
      x[diag_pos[fc.a]] += fc.t;
      x[diag_pos[fc.b]] += fc.t;
      x[fc.pos] = -fc.t;
    }
    for (int w = 0; w < m; ++w) {
      const bool rate = wells[w].control == WellControl::kRate;
      double s = 0;
      for (std::size_t q = 0; q < comp_cell[w].size(); ++q) {
        const double wi = comp_wi[w][q];
        x[diag_pos[comp_cell[w][q]]] += wi;
        if (rate) x[comp_pos[w][q]] = -wi;
        s += wi;
      }
      // A BHP well's pressure is known: its row is decoupled (kept in the pattern so the
      // symbolic analysis stays valid) and scaled like the rate-well rows.
      x[diag_pos[n + w]] = s;
    }
  }
  auto scope = timer.scope("factorize");
  cholmod_factorize(A, L, &cc);
  if (cc.status != CHOLMOD_OK || L->minor < L->n)
    throw common::RunError(
        "built-in flow model: the matrix is not positive definite (CHOLMOD "
        "status " +
        std::to_string(cc.status) + ", column " + std::to_string(L->minor) + ")");
  ++stats.factorizations;
  factored = true;
  factored_dt = dt;
  factored_modes.resize(m);
  for (int w = 0; w < m; ++w) factored_modes[w] = wells[w].control;
  spdlog::debug("built-in flow: factorised for dt = {} s ({} unknowns)", dt, n + m);
}

// Residual of the step equations at (p, pw), in flux form so that each term is computed
// to relative round-off whatever the size of the transmissibility next to it.
void BuiltinModel::Impl::residual(const std::vector<double>& p, const std::vector<double>& pw,
                                  const std::vector<double>& p_old, double dt,
                                  std::vector<double>& r) const {
  r.assign(n + m, 0.0);
  for (int c = 0; c < n; ++c) r[c] = storage[c] / dt * (p[c] - p_old[c]);
  for (const Face& fc : faces) {
    const double flux = fc.t * (p[fc.a] - p[fc.b]);
    r[fc.a] += flux;
    r[fc.b] -= flux;
  }
  for (int w = 0; w < m; ++w) {
    const bool rate = wells[w].control == WellControl::kRate;
    double out = 0;  // rate from the cells into the well
    double s = 0;
    for (std::size_t q = 0; q < comp_cell[w].size(); ++q) {
      const int c = comp_cell[w][q];
      const double g = comp_wi[w][q] * (p[c] - pw[w]);
      r[c] += g;
      out += g;
      s += comp_wi[w][q];
    }
    r[n + w] = rate ? -out - wells[w].target : s * (pw[w] - wells[w].target);
  }
}

// Mass balance of a step on the stored pressures: accumulation against the well volumes.
void BuiltinModel::Impl::balance(const std::vector<double>& p, const std::vector<double>& pw,
                                 const std::vector<double>& p_old, double dt,
                                 StepReport& rep) const {
  double acc = 0, acc_abs = 0;
  for (int c = 0; c < n; ++c) {
    const double a = storage[c] * (p[c] - p_old[c]);
    acc += a;
    acc_abs += std::abs(a);
  }
  rep.wells.resize(m);
  double inj = 0, inj_abs = 0;
  for (int w = 0; w < m; ++w) {
    double q = wells[w].target;
    if (wells[w].control == WellControl::kBhp) {
      q = 0;
      for (std::size_t k = 0; k < comp_cell[w].size(); ++k)
        q += comp_wi[w][k] * (pw[w] - p[comp_cell[w][k]]);
    }
    rep.wells[w] = {q, pw[w]};
    inj += dt * q;
    inj_abs += dt * std::abs(q);
  }
  rep.accumulation = acc;
  rep.injected = inj;
  const double scale = std::max(acc_abs, inj_abs);
  rep.mass_balance_error = scale > 0 ? std::abs(acc - inj) / scale : 0.0;
}

StepReport BuiltinModel::Impl::step(double dt) {
  if (!(std::isfinite(dt) && dt > 0))
    throw std::invalid_argument("built-in flow model: time step must be finite and > 0, got " +
                                num(dt));
  bool same = factored && factored_dt == dt;
  for (int w = 0; same && w < m; ++w) same = factored_modes[w] == wells[w].control;
  StepReport rep;
  rep.dt = dt;
  if (!same) {
    factorize(dt);
    rep.refactored = true;
  }
  const std::vector<double> p_old = state.pressure;
  std::vector<double>& p = state.pressure;
  std::vector<double>& pw = state.well_pressure;
  for (int w = 0; w < m; ++w)
    if (wells[w].control == WellControl::kBhp) pw[w] = wells[w].target;

  const int N = n + m;
  cholmod_dense* B = cholmod_allocate_dense(N, 1, N, CHOLMOD_REAL, &cc);
  if (!B) throw common::RunError("CHOLMOD: cannot allocate the right-hand side");
  std::vector<double> r;
  for (int it = 0; it <= opt.max_refinements; ++it) {
    {
      auto scope = timer.scope("residual");
      residual(p, pw, p_old, dt, r);
      double* b = static_cast<double*>(B->x);
      for (int u = 0; u < N; ++u) b[u] = -r[u];
    }
    cholmod_dense* X = nullptr;
    {
      auto scope = timer.scope("solve");
      X = cholmod_solve(CHOLMOD_A, L, B, &cc);
    }
    if (!X) {
      cholmod_free_dense(&B, &cc);
      throw common::RunError("built-in flow model: CHOLMOD solve failed");
    }
    ++rep.solves;
    const double* x = static_cast<const double*>(X->x);
    double xmax = 0, pmax = 0;
    bool finite = true;
    for (int c = 0; c < n; ++c) {
      p[c] += x[c];
      xmax = std::max(xmax, std::abs(x[c]));
      pmax = std::max(pmax, std::abs(p[c]));
      finite = finite && std::isfinite(p[c]);
    }
    for (int w = 0; w < m; ++w)
      if (wells[w].control == WellControl::kRate) {
        pw[w] += x[n + w];
        xmax = std::max(xmax, std::abs(x[n + w]));
        pmax = std::max(pmax, std::abs(pw[w]));
        finite = finite && std::isfinite(pw[w]);
      }
    cholmod_free_dense(&X, &cc);
    if (!finite) {
      cholmod_free_dense(&B, &cc);
      throw common::RunError("built-in flow model: pressure is not finite after the solve");
    }
    balance(p, pw, p_old, dt, rep);
    if (rep.mass_balance_error <= opt.refine_above) break;
    // A correction below a few ulps of the largest pressure can change nothing more.
    if (it > 0 && xmax <= 8 * std::numeric_limits<double>::epsilon() * pmax) break;
  }
  cholmod_free_dense(&B, &cc);
  stats.solves += rep.solves;
  state.time += dt;
  rep.time = state.time;
  ++stats.steps;
  return rep;
}

BuiltinModel::BuiltinModel(Grid grid, Fluid fluid, std::vector<Well> wells, BuiltinOptions options)
    : impl_(std::make_unique<Impl>(std::move(grid), fluid, std::move(wells), options)) {
  if (options.max_refinements < 0)
    throw std::invalid_argument("BuiltinOptions::max_refinements must be >= 0");
  impl_->setup();
}

BuiltinModel::~BuiltinModel() = default;
BuiltinModel::BuiltinModel(BuiltinModel&&) noexcept = default;
BuiltinModel& BuiltinModel::operator=(BuiltinModel&&) noexcept = default;

const Grid& BuiltinModel::grid() const {
  return impl_->grid;
}
const Fluid& BuiltinModel::fluid() const {
  return impl_->fluid;
}
const std::vector<Well>& BuiltinModel::wells() const {
  return impl_->wells;
}
const State& BuiltinModel::state() const {
  return impl_->state;
}
const BuiltinStats& BuiltinModel::stats() const {
  return impl_->stats;
}
const common::PhaseTimer& BuiltinModel::timer() const {
  return impl_->timer;
}

int BuiltinModel::find_well(const std::string& name) const {
  for (int w = 0; w < impl_->m; ++w)
    if (impl_->wells[w].name == name) return w;
  return -1;
}

const std::vector<double>& BuiltinModel::well_indices(int w) const {
  if (w < 0 || w >= impl_->m) throw std::out_of_range("well_indices: no well " + std::to_string(w));
  return impl_->comp_wi[w];
}

void BuiltinModel::set_state(const State& s) {
  Impl& I = *impl_;
  if (static_cast<int>(s.pressure.size()) != I.n)
    throw std::invalid_argument("set_state: expected " + std::to_string(I.n) +
                                " cell pressures, got " + std::to_string(s.pressure.size()));
  if (!s.well_pressure.empty() && static_cast<int>(s.well_pressure.size()) != I.m)
    throw std::invalid_argument("set_state: expected " + std::to_string(I.m) +
                                " well pressures (or none), got " +
                                std::to_string(s.well_pressure.size()));
  if (!std::isfinite(s.time)) throw std::invalid_argument("set_state: time is not finite");
  for (std::size_t c = 0; c < s.pressure.size(); ++c)
    if (!std::isfinite(s.pressure[c]))
      throw std::invalid_argument("set_state: pressure of cell " + std::to_string(c) +
                                  " is not finite");
  for (double v : s.well_pressure)
    if (!std::isfinite(v)) throw std::invalid_argument("set_state: a well pressure is not finite");
  I.state = s;
  if (s.well_pressure.empty()) I.fill_well_pressures_from_cells();
}

void BuiltinModel::set_uniform_pressure(double p, double time) {
  State s;
  s.time = time;
  s.pressure.assign(impl_->n, p);
  set_state(s);
}

void BuiltinModel::set_control(int w, WellControl control, double target) {
  Impl& I = *impl_;
  if (w < 0 || w >= I.m) throw std::out_of_range("set_control: no well " + std::to_string(w));
  if (!std::isfinite(target))
    throw std::invalid_argument("set_control: well '" + I.wells[w].name +
                                "': target must be finite");
  I.wells[w].control = control;
  I.wells[w].target = target;
  if (control == WellControl::kBhp) I.state.well_pressure[w] = target;
}

StepReport BuiltinModel::step(double dt) {
  return impl_->step(dt);
}

Series BuiltinModel::run(const std::vector<double>& dts, bool keep_pressures) {
  Impl& I = *impl_;
  Series s;
  for (const Well& w : I.wells) s.well_names.push_back(w.name);
  s.rate.assign(I.m, {});
  s.bhp.assign(I.m, {});
  for (double dt : dts) {
    const StepReport r = step(dt);
    s.time.push_back(r.time);
    if (keep_pressures) s.pressure.push_back(I.state.pressure);
    for (int w = 0; w < I.m; ++w) {
      s.rate[w].push_back(r.wells[w].rate);
      s.bhp[w].push_back(r.wells[w].bhp);
    }
    s.mass_balance_error.push_back(r.mass_balance_error);
  }
  return s;
}

double BuiltinModel::fluid_in_place() const {
  const Impl& I = *impl_;
  double v = 0;
  for (int c = 0; c < I.n; ++c)
    v += I.grid.cell_volume() * I.grid.porosity[c] *
         (1 + I.fluid.total_compressibility * (I.state.pressure[c] - I.fluid.reference_pressure));
  return v;
}

}  // namespace flow
