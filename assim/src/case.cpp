#include "assim/case.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "common/fs.hpp"
#include "flow/grid.hpp"

namespace assim {

using namespace common::dim;

namespace {
constexpr double kMilliDarcy = 9.869233e-16;  // m^2
}

const common::Schema& assim_schema() {
  static const common::Schema schema = [] {
    common::Schema s;
    s.integer("seed", 1, "Seed of every random stream (prior, model error, perturbations).");
    s.choice("forward", {"builtin", "openfoam"}, "builtin",
             "Forward model of the members: the built-in solver (flow/builtin.hpp) or "
             "OpenFOAM's fracpipeDarcyFoam (flow/openfoam.hpp), one case folder per member, "
             "restarted from its edited latest time folder each cycle. The same equation.");
    s.section("grid", "2D Cartesian grid (plan view, one layer).");
    for (const char* k : {"grid.nx", "grid.ny"}) {
      auto& n = s.integer(k, std::nullopt, "Cells along x / y.");
      n.required = true;
      n.min = 1;
    }
    auto& ext = s.vector("grid.extent", kLength, 2, std::nullopt, "Size along x and y.");
    ext.required = true;
    ext.min = 0;
    ext.min_exclusive = true;
    auto& th = s.quantity("grid.thickness", kLength, "20 ft", "Layer thickness.");
    th.min = 0;
    th.min_exclusive = true;
    auto& phi = s.number("grid.porosity", 0.2, "Porosity of every cell.");
    phi.min = 0;
    phi.min_exclusive = true;
    phi.max = 1;
    s.section("fluid", "Single-phase slightly compressible fluid (seed eq. 7.14).");
    s.quantity("fluid.viscosity", kViscosity, "1 cP", "mu.").min = 0;
    s.quantity("fluid.total_compressibility", kCompressibility, "1e-5 1/psi", "c_t.").min = 0;
    s.section("prior", "Prior of m = ln(k / 1 mD): Gaussian variogram field (seed 7.12).");
    s.number("prior.ln_k_mean", 3.0, "Mean of ln(k / mD).");
    s.number("prior.ln_k_sd", 0.2, "Standard deviation of ln(k / mD) (> 0).");
    s.quantity("prior.range", kLength, "100 ft", "Variogram range a.").min = 0;
    s.quantity("initial_pressure", kPressure, std::nullopt,
               "Uniform initial pressure of the (biased) model.")
        .required = true;
    s.list("wells", "Wells; each gives one datum per report time.");
    s.string("wells[].name", std::nullopt, "Unique name.").required = true;
    s.string("wells[].cell", std::nullopt, "Cell 'I,J' (1-based column, row).").required = true;
    s.choice("wells[].kind", {"injector", "producer", "monitor"}, std::nullopt,
             "injector: rate given, BHP measured; producer: BHP given, rate measured; "
             "monitor: no flow, pressure measured.")
        .required = true;
    s.quantity("wells[].rate", kRate, "0 m^3/s", "Injection rate (injectors, > 0).");
    s.quantity("wells[].bhp", kPressure, "0 Pa", "Bottom-hole pressure (producers, > 0).");
    s.quantity("wells[].radius", kLength, "0.25 ft", "Wellbore radius.").min = 0;
    s.section("observations", "Measured data and their errors (seed 7.4.1: 10 psi, 1 bbl/d).");
    s.string("observations.file", "",
             "CSV time_s,<well>... in SI (relative to this file); empty: use `truth`.");
    s.quantity("observations.pressure_sd", kPressure, "10 psi", "Error sd of pressures (> 0).");
    s.quantity("observations.rate_sd", kRate, "1 bbl/d", "Error sd of rates (> 0).");
    s.section("truth", "Synthetic truth (seed 7.4.1.2): a field, fractures, its own pressure.");
    s.boolean("truth.enabled", false, "Generate observations from this truth.");
    s.quantity("truth.initial_pressure", kPressure, "3000 psi", "Initial pressure of the truth.");
    s.integer("truth.seed", 1001, "Seed of the truth's field and of the measurement noise.");
    s.string("truth.open_cells", "", "Open-fracture cells, e.g. '10:18,5'.");
    s.quantity("truth.open_permeability", kPermeability, "10000 mD", "k of open cells.").min = 0;
    s.string("truth.sealed_cells", "", "Sealed-fracture cells, e.g. '2:12,2'.");
    s.quantity("truth.sealed_permeability", kPermeability, "0.001 mD", "k of sealed cells.").min =
        0;
    s.section("schedule", "Assimilation cycles, then forecast cycles, each `interval` long.");
    s.quantity("schedule.interval", kTime, "1 d", "Time between data.").min = 0;
    s.integer("schedule.cycles", 100, "Assimilation cycles (one data set each).").min = 1;
    s.integer("schedule.forecast_cycles", 100, "Forecast cycles after the last update.").min = 0;
    s.integer("schedule.steps_per_cycle", 1, "Backward-Euler steps per cycle.").min = 1;
    s.section("ensemble", "Ensemble.");
    s.integer("ensemble.members", 200, "Members N (>= 2).");
    auto& mf = s.number("ensemble.min_member_fraction", 0.8,
                        "The run stops when fewer than this fraction of members remain.");
    mf.min = 0;
    mf.max = 1;
    s.section("model_error", "Psi (seed 7.3): parameter, state and data blocks.");
    s.number("model_error.ln_k_sd", -1, "sd of the parameter part; < 0: prior.ln_k_sd.");
    s.quantity("model_error.range", kLength, "0 m", "Its variogram range; 0: prior.range.").min = 0;
    s.quantity("model_error.pressure_sd", kPressure, "20 psi", "Per-cell pressure error sd.").min =
        0;
    s.number("model_error.data_factor", 0.0, "Data block as this multiple of R (seed: 1).").min = 0;
    s.section("covariance_method", "Seed eq. 7.13 (see docs/assim.md for its reading).");
    s.choice("covariance_method.mode", {"trend", "variance"}, "trend",
             "trend: signed mean of the parameter error; variance: added to Psi's diagonal.");
    s.number("covariance_method.c1", 1.0, "Open-fracture term.").min = 0;
    s.number("covariance_method.tau1", 20.0, "Its time scale (cycles).").min = 1e-9;
    s.number("covariance_method.c2", 0.5, "Sealed-fracture term.").min = 0;
    s.number("covariance_method.tau2", 20.0, "Its time scale (cycles).").min = 1e-9;
    s.list("hypotheses", "Fracture placements run side by side (none: one plain EnKF).");
    s.string("hypotheses[].name", std::nullopt, "Unique name.").required = true;
    s.string("hypotheses[].open_cells", "", "Open-fracture cells 'I,J; ...' (ranges a:b).");
    s.string("hypotheses[].sealed_cells", "", "Sealed-fracture cells.");
    s.string("hypotheses[].mask", "",
             "grid.h5 of the mapper: cells with /fracture != 0 are open (added to open_cells).");
    s.section("update", "Analysis.");
    s.choice("update.solve", {"auto", "exact", "svd"}, "auto",
             "exact Cholesky (auto: when data < members) or truncated SVD.");
    auto& en = s.number("update.svd_energy", 0.99, "Fraction of sum sigma^2 kept by svd.");
    en.min = 0;
    en.min_exclusive = true;
    en.max = 1;
    s.choice("update.method", {"enkf", "esmda"}, "enkf",
             "enkf: sequential EnKF, one update per cycle, members restart from their updated "
             "state; esmda: ES-MDA (Emerick & Reynolds 2013), every member re-run from time 0 "
             "over all assimilation cycles, parameters updated with all data at once, "
             "update.esmda_iterations times with inflated observation errors.");
    s.integer("update.esmda_iterations", 4,
              "ES-MDA: number of assimilations Na (alpha_i = Na unless esmda_alphas is given).")
        .min = 1;
    s.string("update.esmda_alphas", "",
             "ES-MDA: inflation factors 'a1,a2,...' (each >= 1, sum 1/alpha = 1); overrides "
             "esmda_iterations.");
    s.quantity("update.esmda_initial_pressure_sd", kPressure, "0 Pa",
               "ES-MDA: the uniform initial pressure is a parameter too, prior N(initial_pressure, "
               "this^2); 0 = known. (The sequential EnKF corrects a biased initial pressure "
               "through the state; re-runs from t = 0 cannot.)")
        .min = 0;
    s.section("queue", "Where members run.");
    s.choice("queue.kind", {"local", "slurm", "inline"}, "local",
             "local process pool, Slurm job arrays, or inline (inside the driver, no processes).");
    s.integer("queue.width", 0, "local: concurrent members; 0 = cores.").min = 0;
    s.integer("queue.retries", 1, "Extra attempts for a failed member.").min = 0;
    s.quantity("queue.timeout", kTime, "0 s", "Per attempt; 0 = none.").min = 0;
    s.string("queue.partition", "", "slurm: partition (empty: default).");
    s.section("output", "Output.");
    s.integer("output.ensemble_every", 1,
              "Full prior/posterior ensembles in assim.h5 every this many cycles (+ last).")
        .min = 1;
    s.boolean("output.figures", false, "Run assim/plot_assim.py at the end.");
    s.section("testing", "Test-only switches.");
    s.string("testing.fail_members", "", "0-based members whose forward run fails, '3,7'.");
    s.integer("testing.fail_from_cycle", 0, "Cycle from which they fail.").min = 0;
    s.quantity("testing.member_delay", kTime, "0 s", "Sleep in each member run.").min = 0;
    return s;
  }();
  return schema;
}

Eigen::VectorXd Case::data_variances() const {
  Eigen::VectorXd r(data());
  for (int w = 0; w < data(); ++w) r(w) = wells[w].data_sd * wells[w].data_sd;
  return r;
}

flow::Grid Case::grid(const Eigen::VectorXd& ln_k) const {
  flow::Grid g;
  g.nx = nx;
  g.ny = ny;
  g.nz = 1;
  g.dx = dx;
  g.dy = dy;
  g.dz = thickness;
  g.kx.resize(cells());
  for (int c = 0; c < cells(); ++c) g.kx[c] = std::exp(ln_k(c)) * kMilliDarcy;
  g.ky = g.kx;
  g.kz = g.kx;
  g.porosity.assign(cells(), porosity);
  return g;
}

std::vector<flow::Well> Case::flow_wells() const {
  std::vector<flow::Well> ws;
  for (const WellSpec& s : wells) {
    flow::Well w;
    w.name = s.name;
    w.completions = {flow::Completion{s.cell % nx, s.cell / nx, 0, 0}};
    w.radius = s.radius;
    w.control = s.kind == WellKind::kProducer ? flow::WellControl::kBhp : flow::WellControl::kRate;
    w.target = s.target;
    ws.push_back(w);
  }
  return ws;
}

namespace {
std::vector<int> cells_at(const common::Config& c, const std::string& key, int nx, int ny) {
  try {
    return parse_cells(c.string(key), nx, ny);
  } catch (const std::invalid_argument& e) {
    throw c.error(key, e.what());
  }
}
std::string resolve(const std::string& dir, const std::string& f) {
  if (f.empty() || std::filesystem::path(f).is_absolute()) return f;
  return (std::filesystem::path(dir) / f).string();
}
}  // namespace

Case load_case_text(const std::string& text, const std::string& name, const std::string& dir,
                    bool read_files) {
  const common::Config c = common::Config::load_string(text, name, assim_schema());
  Case k;
  k.file = name;
  k.dir = dir;
  k.text = text;
  k.effective = c.effective_yaml();
  k.seed = c.integer("seed");
  k.forward = c.string("forward");
  k.nx = static_cast<int>(c.integer("grid.nx"));
  k.ny = static_cast<int>(c.integer("grid.ny"));
  const auto ext = c.vector("grid.extent");
  k.dx = ext[0] / k.nx;
  k.dy = ext[1] / k.ny;
  k.thickness = c.quantity("grid.thickness");
  k.porosity = c.number("grid.porosity");
  k.fluid.viscosity = c.quantity("fluid.viscosity");
  k.fluid.total_compressibility = c.quantity("fluid.total_compressibility");
  if (!(k.fluid.viscosity > 0)) throw c.error("fluid.viscosity", "must be > 0");
  if (!(k.fluid.total_compressibility > 0))
    throw c.error("fluid.total_compressibility", "must be > 0");
  k.ln_k_mean = c.number("prior.ln_k_mean");
  k.ln_k_sd = c.number("prior.ln_k_sd");
  if (!(k.ln_k_sd > 0))
    throw c.error("prior.ln_k_sd",
                  fmt::format("must be > 0 (a standard deviation), got {}", k.ln_k_sd));
  k.range = c.quantity("prior.range");
  if (!(k.range > 0)) throw c.error("prior.range", "must be > 0");
  k.initial_pressure = c.quantity("initial_pressure");
  k.fluid.reference_pressure = k.initial_pressure;
  const double p_sd = c.quantity("observations.pressure_sd");
  const double q_sd = c.quantity("observations.rate_sd");
  if (!(p_sd > 0)) throw c.error("observations.pressure_sd", "must be > 0 (a standard deviation)");
  if (!(q_sd > 0)) throw c.error("observations.rate_sd", "must be > 0 (a standard deviation)");
  if (c.list_size("wells") == 0) throw c.error("wells", "at least one well is needed");
  for (std::size_t w = 0; w < c.list_size("wells"); ++w) {
    const std::string p = fmt::format("wells[{}].", w);
    WellSpec s;
    s.name = c.string(p + "name");
    for (const auto& o : k.wells)
      if (o.name == s.name) throw c.error(p + "name", "duplicate well name '" + s.name + "'");
    const auto cell = cells_at(c, p + "cell", k.nx, k.ny);
    if (cell.size() != 1) throw c.error(p + "cell", "expected one cell 'I,J'");
    s.cell = cell[0];
    const std::string kind = c.string(p + "kind");
    s.radius = c.quantity(p + "radius");
    if (kind == "injector") {
      s.kind = WellKind::kInjector;
      s.target = c.quantity(p + "rate");
      if (!(s.target > 0)) throw c.error(p + "rate", "an injector needs a rate > 0");
      s.data_sd = p_sd;
    } else if (kind == "producer") {
      s.kind = WellKind::kProducer;
      s.target = c.quantity(p + "bhp");
      if (!(s.target > 0)) throw c.error(p + "bhp", "a producer needs a bhp > 0");
      s.data_sd = q_sd;
    } else {
      s.kind = WellKind::kMonitor;
      s.data_sd = p_sd;
    }
    k.wells.push_back(s);
  }
  k.observations_file = resolve(dir, c.string("observations.file"));
  k.truth.enabled = c.boolean("truth.enabled");
  if (k.truth.enabled == !k.observations_file.empty())
    throw c.error(k.truth.enabled ? "truth.enabled" : "observations.file",
                  "give exactly one source of observations: observations.file or "
                  "truth.enabled = true");
  k.truth.initial_pressure = c.quantity("truth.initial_pressure");
  k.truth.seed = c.integer("truth.seed");
  k.truth.open = cells_at(c, "truth.open_cells", k.nx, k.ny);
  k.truth.sealed = cells_at(c, "truth.sealed_cells", k.nx, k.ny);
  k.truth.open_ln_k = std::log(c.quantity("truth.open_permeability") / kMilliDarcy);
  k.truth.sealed_ln_k = std::log(c.quantity("truth.sealed_permeability") / kMilliDarcy);
  k.interval = c.quantity("schedule.interval");
  if (!(k.interval > 0)) throw c.error("schedule.interval", "must be > 0");
  k.cycles = static_cast<int>(c.integer("schedule.cycles"));
  k.forecast_cycles = static_cast<int>(c.integer("schedule.forecast_cycles"));
  k.steps_per_cycle = static_cast<int>(c.integer("schedule.steps_per_cycle"));
  k.members = static_cast<int>(c.integer("ensemble.members"));
  if (k.members < 2)
    throw c.error("ensemble.members",
                  fmt::format("an ensemble needs at least 2 members (anomalies and a "
                              "covariance), got {}",
                              k.members));
  k.min_member_fraction = c.number("ensemble.min_member_fraction");
  k.me_ln_k_sd = c.number("model_error.ln_k_sd");
  if (k.me_ln_k_sd < 0) k.me_ln_k_sd = k.ln_k_sd;
  k.me_range = c.quantity("model_error.range");
  if (!(k.me_range > 0)) k.me_range = k.range;
  k.me_pressure_sd = c.quantity("model_error.pressure_sd");
  k.me_data_factor = c.number("model_error.data_factor");
  k.cm_mode = c.string("covariance_method.mode");
  k.c1 = c.number("covariance_method.c1");
  k.tau1 = c.number("covariance_method.tau1");
  k.c2 = c.number("covariance_method.c2");
  k.tau2 = c.number("covariance_method.tau2");
  for (std::size_t h = 0; h < c.list_size("hypotheses"); ++h) {
    const std::string p = fmt::format("hypotheses[{}].", h);
    Hypothesis hy;
    hy.name = c.string(p + "name");
    if (hy.name.empty() || hy.name.find_first_of("/ \\") != std::string::npos)
      throw c.error(p + "name", "expected a name without '/' or spaces");
    for (const auto& o : k.hypotheses)
      if (o.name == hy.name) throw c.error(p + "name", "duplicate hypothesis '" + hy.name + "'");
    hy.cells.open = cells_at(c, p + "open_cells", k.nx, k.ny);
    hy.cells.sealed = cells_at(c, p + "sealed_cells", k.nx, k.ny);
    const std::string mask = resolve(dir, c.string(p + "mask"));
    if (!mask.empty() && read_files) {
      flow::Grid g;
      try {
        g = flow::read_grid_h5(mask);
      } catch (const std::exception& e) {
        throw c.error(p + "mask", e.what());
      }
      if (g.nx != k.nx || g.ny != k.ny || g.nz != 1)
        throw c.error(p + "mask", fmt::format("grid is {} x {} x {}, the case is {} x {} x 1", g.nx,
                                              g.ny, g.nz, k.nx, k.ny));
      for (int cc = 0; cc < static_cast<int>(g.fracture.size()); ++cc)
        if (g.fracture[cc] != 0) hy.cells.open.push_back(cc);
    }
    k.hypotheses.push_back(hy);
  }
  if (k.hypotheses.empty()) k.hypotheses.push_back(Hypothesis{"plain", {}});
  k.analysis.solve = c.string("update.solve");
  k.analysis.svd_energy = c.number("update.svd_energy");
  k.method = c.string("update.method");
  k.esmda_p0_sd = c.quantity("update.esmda_initial_pressure_sd");
  {
    const std::string text_alphas = c.string("update.esmda_alphas");
    if (text_alphas.find_first_not_of(" ") == std::string::npos) {
      const Eigen::VectorXd a =
          esmda_alphas(static_cast<int>(c.integer("update.esmda_iterations")));
      k.esmda_alphas.assign(a.data(), a.data() + a.size());
    } else {
      std::stringstream ss(text_alphas);
      std::string item;
      double inv = 0;
      while (std::getline(ss, item, ',')) {
        double a = 0;
        try {
          a = std::stod(item);
        } catch (const std::exception&) {
          throw c.error("update.esmda_alphas", "expected numbers 'a1,a2,...', got '" + item + "'");
        }
        if (!(a >= 1) || !std::isfinite(a))
          throw c.error("update.esmda_alphas", fmt::format("each alpha must be >= 1, got {}", a));
        k.esmda_alphas.push_back(a);
        inv += 1 / a;
      }
      if (std::abs(inv - 1) > 1e-6)
        throw c.error(
            "update.esmda_alphas",
            fmt::format("the sum of 1/alpha must be 1 (Emerick & Reynolds), got {:.6g}", inv));
    }
  }
  const std::string qk = c.string("queue.kind");
  k.inline_runs = qk == "inline";
  k.queue.kind = k.inline_runs ? "local" : qk;
  k.queue.width = static_cast<int>(c.integer("queue.width"));
  k.queue.retries = static_cast<int>(c.integer("queue.retries"));
  k.queue.timeout_s = c.quantity("queue.timeout");
  k.queue.partition = c.string("queue.partition");
  k.ensemble_every = static_cast<int>(c.integer("output.ensemble_every"));
  k.figures = c.boolean("output.figures");
  {
    std::stringstream ss(c.string("testing.fail_members"));
    std::string item;
    while (std::getline(ss, item, ',')) {
      if (item.find_first_not_of(" ") == std::string::npos) continue;
      try {
        const int m = std::stoi(item);
        if (m < 0 || m >= k.members) throw std::out_of_range("member");
        k.fail_members.push_back(m);
      } catch (const std::exception&) {
        throw c.error("testing.fail_members", "expected 0-based member indices '3,7'");
      }
    }
  }
  k.fail_from_cycle = static_cast<int>(c.integer("testing.fail_from_cycle"));
  k.member_delay_s = c.quantity("testing.member_delay");
  if (read_files && !k.observations_file.empty()) {
    // read now so that a bad file is an input error before anything is written
    (void)read_observations_csv(k, k.observations_file);
  }
  return k;
}

Case load_case(const std::string& path, bool read_files) {
  std::string text;
  try {
    text = common::read_file(path);
  } catch (const std::exception& e) {
    throw common::InputError(common::Location{path, 0}, "", e.what());
  }
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return load_case_text(text, path, dir.empty() ? "." : dir, read_files);
}

Observations read_observations_csv(const Case& c, const std::string& path) {
  const common::Location where{path, 0};
  std::ifstream in(path);
  if (!in) throw common::InputError(where, "observations.file", "cannot read the file");
  std::string line;
  int lineno = 0;
  if (!std::getline(in, line))
    throw common::InputError(where, "observations.file", "empty file, expected a header");
  ++lineno;
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    std::string t;
    while (std::getline(ss, t, ',')) {
      const auto b = t.find_first_not_of(" \t\r"), e = t.find_last_not_of(" \t\r");
      head.push_back(b == std::string::npos ? "" : t.substr(b, e - b + 1));
    }
  }
  if (head.empty() || head[0] != "time_s")
    throw common::InputError({path, 1}, "observations.file",
                             "the header must start with time_s, then one column per well");
  std::vector<int> col_of(c.data(), -1);
  for (std::size_t h = 1; h < head.size(); ++h) {
    int w = -1;
    for (int i = 0; i < c.data(); ++i)
      if (c.wells[i].name == head[h]) w = i;
    if (w < 0)
      throw common::InputError({path, 1}, "observations.file",
                               "column '" + head[h] + "' is not a well of the case");
    col_of[w] = static_cast<int>(h);
  }
  for (int w = 0; w < c.data(); ++w)
    if (col_of[w] < 0)
      throw common::InputError({path, 1}, "observations.file",
                               "no column for well '" + c.wells[w].name + "'");
  Observations o;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<double> v;
    std::stringstream ss(line);
    std::string t;
    while (std::getline(ss, t, ',')) {
      try {
        std::size_t used = 0;
        v.push_back(std::stod(t, &used));
        if (!std::isfinite(v.back())) throw std::invalid_argument("nan");
      } catch (const std::exception&) {
        throw common::InputError({path, lineno}, "observations.file",
                                 "'" + t + "' is not a finite number");
      }
    }
    if (v.size() != head.size())
      throw common::InputError({path, lineno}, "observations.file",
                               fmt::format("{} values, the header has {}", v.size(), head.size()));
    rows.push_back(v);
  }
  if (static_cast<int>(rows.size()) < c.cycles)
    throw common::InputError(
        where, "observations.file",
        fmt::format("{} rows of data, schedule.cycles needs {}", rows.size(), c.cycles));
  o.data.resize(static_cast<Eigen::Index>(rows.size()), c.data());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    o.time.push_back(rows[r][0]);
    const double expect = (r + 1) * c.interval;
    if (std::abs(rows[r][0] - expect) > 1e-6 * c.interval)
      throw common::InputError({path, static_cast<int>(r) + 2}, "observations.file",
                               fmt::format("time {} s, expected {} s (schedule.interval x {})",
                                           rows[r][0], expect, r + 1));
    for (int w = 0; w < c.data(); ++w) o.data(static_cast<Eigen::Index>(r), w) = rows[r][col_of[w]];
  }
  return o;
}

void write_observations_csv(const Case& c, const Observations& o, const std::string& path) {
  std::string s = "time_s";
  for (const auto& w : c.wells) s += "," + w.name;
  s += "\n";
  for (std::size_t r = 0; r < o.time.size(); ++r) {
    s += fmt::format("{:.17g}", o.time[r]);
    for (int w = 0; w < c.data(); ++w) s += fmt::format(",{:.17g}", o.data(r, w));
    s += "\n";
  }
  common::write_file_atomic(path, s);
}

}  // namespace assim
