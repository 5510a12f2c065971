#include "fracsim/run.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numeric>
#include <queue>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <Eigen/Dense>

#include "common/error.hpp"
#include "common/fs.hpp"
#include "common/log.hpp"
#include "common/summary.hpp"
#include "common/version.hpp"

namespace fracsim {
namespace {

// Wall displacements that give the in-situ stress (DESIGN 3.2, seed 2.4: d = stress /
// modulus), refined by the measured wall reactions until within 0.5%.
std::array<double, 2> apply_in_situ_stress(Model& m, MechanicsSolver& solver, Eigen::VectorXd& u,
                                           const Calibration& cal, double sx, double sy) {
  const double E = cal.measured.plane_strain_modulus, nu = cal.measured.nu_inplane;
  const Box b = m.container();
  // Inverse of the in-plane law, per wall: displacement d = strain x length / 2.
  Eigen::Matrix2d C;
  C << 1.0 / E, -nu / E, -nu / E, 1.0 / E;
  const Eigen::Vector2d target(sx, sy);
  Eigen::Vector2d strain = C * target;
  std::array<double, 2> achieved{0, 0};
  for (int it = 0; it < 12; ++it) {
    m.walls.displacement = {strain[0] * b.width / 2, strain[0] * b.width / 2,
                            strain[1] * b.height / 2, strain[1] * b.height / 2};
    solver.solve(m, u);
    const auto f = wall_forces(m, u);
    achieved = {0.5 * (f[kLeft] + f[kRight]) / b.height, 0.5 * (f[kBottom] + f[kTop]) / b.width};
    const Eigen::Vector2d got(achieved[0], achieved[1]);
    const double err = (got - target).norm() / target.norm();
    spdlog::debug("in-situ stress iteration {}: {:.4g} x {:.4g} MPa (error {:.2g})", it,
                  got[0] / 1e6, got[1] / 1e6, err);
    if (err < 5e-3) return achieved;
    strain += C * (target - got);
  }
  spdlog::warn(
      "in-situ stress: walls give {:.4g} x {:.4g} MPa against {:.4g} x {:.4g} MPa after "
      "12 corrections (the packing may be jammed or too small)",
      achieved[0] / 1e6, achieved[1] / 1e6, sx / 1e6, sy / 1e6);
  return achieved;
}

// Calibration of the scene's packing (DESIGN 3.2), cached beside the packing: the key is
// the packing's key plus every input of the calibration.
Calibration calibrate_scene(const Scene& scene, const Packing& packing, const std::string& cache,
                            bool* from_cache) {
  *from_cache = false;
  const MechParams& b = scene.mech;
  const std::string key = common::sha256_hex(
      fmt::format("calibration-v1 {} {:.17g} {:.17g} {} {:.17g} {:.17g} {:.17g} {:.17g} {:.17g}",
                  packing_cache_key(scene.packing), scene.plane_strain_modulus(),
                  scene.poisson_ratio, scene.calibrate_poisson, scene.calibration_strain,
                  b.shear_ratio, b.width_factor, b.wall_stiffness_factor, b.anchor_factor));
  const std::string file = cache.empty() ? "" : cache + "/calibration-" + key + ".json";
  if (!file.empty() && std::filesystem::exists(file)) {
    try {
      const auto j = nlohmann::json::parse(common::read_file(file));
      Calibration c;
      c.params = b;
      c.params.beam_E = j.at("beam_E");
      c.params.shear_ratio = j.at("shear_ratio");
      c.measured.plane_strain_modulus = j.at("plane_strain_modulus");
      c.measured.nu_inplane = j.at("nu_inplane");
      c.measured.poisson_ratio = j.at("poisson_ratio");
      c.target_modulus = j.at("target_modulus");
      c.target_poisson = j.at("target_poisson");
      c.poisson_reachable = j.at("poisson_reachable");
      c.tests = j.at("tests");
      c.note = j.at("note");
      *from_cache = true;
      return c;
    } catch (const std::exception& e) {
      spdlog::warn("ignoring unreadable calibration cache {}: {}", file, e.what());
    }
  }
  Calibration c;
  MechParams mech = scene.mech;
  const double dmean = scene.packing.r_min + scene.packing.r_max;
  const double sample_side = 80 * dmean;
  bool match_here = scene.calibrate_poisson;
  if (scene.calibrate_poisson &&
      (scene.packing.box.width > sample_side || scene.packing.box.height > sample_side)) {
    // The Poisson ratio search takes several biaxial tests: run it on an 80-diameter
    // sample of the same rock, then scale E' on the full packing in one test.
    PackingParams sp = scene.packing;
    sp.box = Box{0, 0, std::min(sample_side, scene.packing.box.width),
                 std::min(sample_side, scene.packing.box.height)};
    const Packing sample = load_or_generate_packing(sp, cache);
    const Calibration c0 = calibrate(sample, mech, scene.plane_strain_modulus(),
                                     scene.poisson_ratio, true, scene.calibration_strain);
    mech.shear_ratio = c0.params.shear_ratio;
    match_here = false;
    c = calibrate(packing, mech, scene.plane_strain_modulus(), scene.poisson_ratio, false,
                  scene.calibration_strain);
    c.poisson_reachable = c0.poisson_reachable;
    c.tests += c0.tests;
    c.note = c0.note;
    c.note = fmt::format(
        "calibrated E' = {:.4g} Pa (beam E = {:.4g} Pa, shear ratio G/E = {:.3g} from a "
        "{:.3g} m sample); lattice Poisson ratio (plane strain) {:.3f}, target {:.3f}{}",
        c.measured.plane_strain_modulus, c.params.beam_E, mech.shear_ratio, sample_side,
        c.measured.poisson_ratio, scene.poisson_ratio,
        c0.poisson_reachable ? "" : c0.note.substr(c0.note.find(" is out of reach")));
  }
  if (match_here || !scene.calibrate_poisson)
    c = calibrate(packing, mech, scene.plane_strain_modulus(), scene.poisson_ratio, match_here,
                  scene.calibration_strain);
  if (!file.empty()) {
    nlohmann::json j = {{"beam_E", c.params.beam_E},
                        {"shear_ratio", c.params.shear_ratio},
                        {"plane_strain_modulus", c.measured.plane_strain_modulus},
                        {"nu_inplane", c.measured.nu_inplane},
                        {"poisson_ratio", c.measured.poisson_ratio},
                        {"target_modulus", c.target_modulus},
                        {"target_poisson", c.target_poisson},
                        {"poisson_reachable", c.poisson_reachable},
                        {"tests", c.tests},
                        {"note", c.note}};
    try {
      common::write_json_atomic(file, j);
    } catch (const std::exception& e) {
      spdlog::warn("could not cache the calibration: {}", e.what());
    }
  }
  return c;
}

}  // namespace

Snapshot detail::take_snapshot(const Model& m, const Eigen::VectorXd& u, double t) {
  Snapshot s;
  s.time = t;
  const int n = m.particles();
  s.ux.resize(n);
  s.uy.resize(n);
  s.theta.resize(n);
  for (int i = 0; i < n; ++i) {
    s.ux[i] = u[3 * i];
    s.uy[i] = u[3 * i + 1];
    s.theta[i] = u[3 * i + 2];
  }
  s.bond_state.reserve(m.bonds());
  for (auto st : m.state) s.bond_state.push_back(static_cast<std::int32_t>(st));
  return s;
}

namespace detail {

// Per source (injection point or perforation cluster): the broken and pre-cut bonds
// that are nearer to it than to any other source along the crack network (the perforation
// notch is part of its fracture), their extent along the principal axis, largest aperture and the
// deviation of that axis from S_Hmax (y). broken_bonds counts only bonds broken by the run.
nlohmann::json fracture_summary(const Scene& scene, const RunResult& r, const Model& m,
                                const Eigen::VectorXd& u) {
  nlohmann::json out = nlohmann::json::array();
  const Packing& p = r.packing;
  // The cracked bonds (broken, and pre-cut ones such as perforation notches) form a graph:
  // two are joined when their midpoints lie within 3 r_max (a crack runs between particles,
  // so consecutive cracked bonds need not share a particle; those that do are that close).
  // The voids that hold fluid at the end (r.wet_voids) are nodes of the graph too, so a
  // crack the cluster's fluid reached through a stretch of voids (a crack passes bondless
  // pairs; with flow.voids_stay_open such a stretch can be longer than the 3 r_max link)
  // is that cluster's; they only connect: lengths and apertures are of cracked bonds.
  std::vector<int> cracked;
  for (int b = 0; b < m.bonds(); ++b)
    if (m.state[b] != BondState::kIntact) cracked.push_back(b);
  const std::size_t nc = cracked.size(), nn = nc + r.wet_voids.size();
  std::vector<std::array<double, 2>> mid(nn);
  for (std::size_t q = 0; q < nn; ++q) {
    const auto [i, j] = q < nc ? std::array<int, 2>{p.bonds[cracked[q]].i, p.bonds[cracked[q]].j}
                               : r.wet_voids[q - nc];
    mid[q] = {0.5 * (p.x[i] + p.x[j]), 0.5 * (p.y[i] + p.y[j])};
  }
  const double h = 3 * scene.packing.r_max;
  std::map<std::pair<long, long>, std::vector<int>> cells;
  auto cell_of = [&](const std::array<double, 2>& c) {
    return std::pair<long, long>{std::lround(std::floor(c[0] / h)),
                                 std::lround(std::floor(c[1] / h))};
  };
  for (std::size_t q = 0; q < nn; ++q) cells[cell_of(mid[q])].push_back(static_cast<int>(q));
  // Each cracked bond belongs to the source nearest to it along that graph (multi-source
  // Dijkstra, path length through the midpoints, seeded by the bonds within 4 r_max of each
  // source). Fractures of two clusters that have joined are so split where their paths
  // from the clusters meet, instead of both clusters reporting the joined whole.
  std::vector<double> dist(nn, std::numeric_limits<double>::infinity());
  std::vector<int> owner(nn, -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (std::size_t k = 0; k < r.sources.size(); ++k)
    for (std::size_t q = 0; q < nn; ++q) {
      const double d = std::hypot(mid[q][0] - r.sources[k].x, mid[q][1] - r.sources[k].y);
      if (d < 4 * scene.packing.r_max && d < dist[q]) {
        dist[q] = d;
        owner[q] = static_cast<int>(k);
        queue.emplace(d, static_cast<int>(q));
      }
    }
  while (!queue.empty()) {
    const auto [d, q] = queue.top();
    queue.pop();
    if (d > dist[q]) continue;
    const auto key = cell_of(mid[q]);
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy) {
        auto it = cells.find({key.first + dx, key.second + dy});
        if (it == cells.end()) continue;
        for (int o : it->second) {
          const double step = std::hypot(mid[o][0] - mid[q][0], mid[o][1] - mid[q][1]);
          if (step > h || d + step >= dist[o]) continue;
          dist[o] = d + step;
          owner[o] = owner[q];
          queue.emplace(dist[o], o);
        }
      }
  }
  for (std::size_t k = 0; k < r.sources.size(); ++k) {
    const FractureSource& inj = r.sources[k];
    std::vector<double> xs, ys;
    double max_ap = 0;
    long broken = 0;
    for (std::size_t q = 0; q < nc; ++q) {
      if (owner[q] != static_cast<int>(k)) continue;
      const int b = cracked[q];
      const Bond& bd = p.bonds[b];
      broken += m.state[b] == BondState::kBroken;
      xs.push_back(0.5 * (p.x[bd.i] + p.x[bd.j]));
      ys.push_back(0.5 * (p.y[bd.i] + p.y[bd.j]));
      const double dx = p.x[bd.j] - p.x[bd.i], dy = p.y[bd.j] - p.y[bd.i], len = std::hypot(dx, dy);
      max_ap = std::max(
          max_ap,
          (dx * (u[3 * bd.j] - u[3 * bd.i]) + dy * (u[3 * bd.j + 1] - u[3 * bd.i + 1])) / len);
    }
    double length = 0, deviation = 0;
    if (xs.size() >= 2) {
      double mx = 0, my = 0;
      for (std::size_t q = 0; q < xs.size(); ++q) {
        mx += xs[q];
        my += ys[q];
      }
      mx /= xs.size();
      my /= xs.size();
      double sxx = 0, syy = 0, sxy = 0;
      for (std::size_t q = 0; q < xs.size(); ++q) {
        sxx += (xs[q] - mx) * (xs[q] - mx);
        syy += (ys[q] - my) * (ys[q] - my);
        sxy += (xs[q] - mx) * (ys[q] - my);
      }
      const double ang = 0.5 * std::atan2(2 * sxy, sxx - syy);  // principal axis from x
      const double tx = std::cos(ang), ty = std::sin(ang);
      double lo = 1e300, hi = -1e300;
      for (std::size_t q = 0; q < xs.size(); ++q) {
        const double s = (xs[q] - mx) * tx + (ys[q] - my) * ty;
        lo = std::min(lo, s);
        hi = std::max(hi, s);
      }
      length = hi - lo;
      deviation = std::abs(90.0 - std::abs(ang * 180.0 / M_PI));  // from the y axis
    }
    // The tip: the fracture point farthest from the source. Its signed angle from the
    // S_Hmax (y) axis, positive toward +x, tells which way the fracture turned (two
    // fractures repelling each other turn to opposite signs).
    double tip_x = inj.x, tip_y = inj.y, reach = 0;
    for (std::size_t q = 0; q < xs.size(); ++q) {
      const double dd = std::hypot(xs[q] - inj.x, ys[q] - inj.y);
      if (dd > reach) reach = dd, tip_x = xs[q], tip_y = ys[q];
    }
    const double tip_angle =
        reach > 0 ? std::atan2(tip_x - inj.x, std::abs(tip_y - inj.y)) * 180.0 / M_PI : 0.0;
    out.push_back({{"perforation", inj.name},
                   {"source_m", {inj.x, inj.y}},
                   {"broken_bonds", broken},
                   {"length_m", length},
                   {"reach_m", reach},
                   {"tip_m", {tip_x, tip_y}},
                   {"tip_angle_deg", tip_angle},
                   {"max_aperture_m", max_ap},
                   {"tip_deviation_deg", deviation}});
  }
  return out;
}

}  // namespace detail

Breakdown find_breakdown(const std::vector<double>& time, const std::vector<double>& pressure,
                         double drop) {
  Breakdown b;
  if (pressure.empty()) return b;
  for (std::size_t k = 0; k < pressure.size(); ++k) {
    if (pressure[k] > pressure[b.index]) b.index = k;
    if (pressure[k] < (1.0 - drop) * pressure[b.index]) {
      b.fell = true;
      break;
    }
  }
  b.pressure = pressure[b.index];
  b.time = b.index < time.size() ? time[b.index] : 0.0;
  return b;
}

RunResult simulate(const Scene& scene, const RunOptions& opt) {
  RunResult r;
  common::PhaseTimer timer;
  const auto t_start = std::chrono::steady_clock::now();
  r.effects.push_back("mechanics");
  std::string cache;
  {
    auto sc = timer.scope("genesis");
    if (scene.packing_cache && opt.cache_dir != "-")
      cache = opt.cache_dir.empty() ? common::cache_dir() : opt.cache_dir;
    bool from_cache = false;
    r.packing = load_or_generate_packing(scene.packing, cache, &from_cache);
    spdlog::info("packing: {} particles, {} bonds, porosity {:.3f}, coordination {:.2f}{}",
                 r.packing.size(), r.packing.bonds.size(), r.packing.porosity,
                 r.packing.coordination, from_cache ? " (from cache)" : "");
  }
  {
    auto sc = timer.scope("calibration");
    bool from_cache = false;
    r.calibration = calibrate_scene(scene, r.packing, cache, &from_cache);
    const std::string note = r.calibration.note + (from_cache ? " (from cache)" : "");
    if (!r.calibration.poisson_reachable && scene.calibrate_poisson)
      spdlog::warn("{}", note);
    else
      spdlog::info("{}", note);
  }
  Model m(r.packing, r.calibration.params);
  std::unique_ptr<MechanicsSolver> solver;
  if (scene.solver == "relaxation")
    solver = make_relaxation_solver(scene.relaxation);
  else
    solver = make_direct_solver();
  spdlog::info("mechanics solver: {}", solver->name());
  spdlog::info(
      "weak anchor {:.1e} x mean bond stiffness on every dof keeps K definite when "
      "particles float free",
      m.params().anchor_factor);
  Eigen::VectorXd u = Eigen::VectorXd::Zero(m.dofs());

  if (scene.intact_margin > 0) {
    // The walls stand for the intact far field: the bonds of the particles within the
    // margin do not break, except at a wall a well lies on (the wells' symmetry plane, where
    // fractures start). Before the in-situ stress, so that settling leaves the margin whole.
    std::vector<std::vector<int>> well_discs;
    for (const Scene::Well& w : scene.wells)
      well_discs.push_back(discs_near_segment(r.packing, w.x0, w.y0, w.x1, w.y1, w.radius));
    const std::vector<char> margin = far_wall_discs(
        r.packing, scene.packing.box, scene.intact_margin, well_discs, scene.packing.r_max);
    for (Bond& bd : r.packing.bonds)
      if (margin[bd.i] || margin[bd.j]) {
        bd.eps_c = bd.phi_c = 1e30;
        ++r.intact_margin_bonds;
      }
    r.effects.push_back("intact_margin");
    spdlog::info("intact margin {:.4g} m at the walls: {} of {} bonds cannot break",
                 scene.intact_margin, r.intact_margin_bonds, r.packing.bonds.size());
  }

  if (scene.s_hmin > 0 || scene.s_hmax > 0) {
    auto sc = timer.scope("in_situ_stress");
    r.effects.push_back("in_situ_stress");
    r.in_situ_stress =
        apply_in_situ_stress(m, *solver, u, r.calibration, scene.s_hmin, scene.s_hmax);
    spdlog::info("in-situ stress: S_hmin {:.4g} MPa (x), S_Hmax {:.4g} MPa (y) from the walls",
                 r.in_situ_stress[0] / 1e6, r.in_situ_stress[1] / 1e6);
    if (scene.failure_from_in_situ) {
      m.failure_reference = u;
      r.effects.push_back("failure_strain_induced");
      if (scene.has_flow())
        spdlog::warn(
            "mechanics.failure_strain: induced with fluid in the cracks: a crack pore's pressure "
            "stretches the intact bonds beside it, and this criterion does not set their in-situ "
            "compression against it, so face bonds break below the closure stress (measured: a "
            "notch filled at half its 100 MPa closure, 4 bonds; with total, none; "
            "docs/verification.md). Use total for fluid-driven fractures under confinement");
    }
    // Bonds the in-situ stress alone takes past the failure criterion: the rock cannot carry
    // that stress there; they break as the rock settles, before pumping (run_coupled).
    const std::vector<double> tau = failure_indices(m, u);
    long over = 0;
    int worst = 0;
    for (int b = 0; b < static_cast<int>(tau.size()); ++b) {
      over += tau[b] > 1.0;
      if (tau[b] > tau[worst]) worst = b;
    }
    r.in_situ_overstressed_bonds = over;
    if (over > 0) {
      const Bond& bd = r.packing.bonds[worst];
      spdlog::warn(
          "in-situ stress: {} bond(s) past the failure criterion before pumping, the worst "
          "(failure index {:.3g}) at ({:.4g}, {:.4g}) m: they break as the rock settles, before "
          "pumping",
          over, tau[worst], 0.5 * (r.packing.x[bd.i] + r.packing.x[bd.j]),
          0.5 * (r.packing.y[bd.i] + r.packing.y[bd.j]));
    }
  }
  for (const Crack& c : scene.cracks) {
    CrackResult cr;
    cr.crack = c;
    cr.cuts = cut_bonds(r.packing, c);
    open_crack(m, cr.cuts);
    spdlog::info("crack at ({:.4g}, {:.4g}) m, 2a = {:.4g} m: {} bonds cut", c.cx, c.cy,
                 2 * c.half_length, cr.cuts.size());
    r.cracks.push_back(std::move(cr));
  }
  if (!scene.cracks.empty()) r.effects.push_back("cracks");
  if (scene.boundary == "sneddon_far_field") {
    // Load ramping scales the far field too: set it for the full pressure, scale below.
    prescribe_sneddon_far_field(m, scene.cracks.at(0), r.calibration.measured.plane_strain_modulus,
                                r.calibration.measured.poisson_ratio);
    r.effects.push_back("exact_far_field");
    spdlog::info("boundary: {} edge dofs held at the exact Sneddon far field", m.tethers.size());
  }
  const std::vector<Tether> full_tethers = m.tethers;
  bool pressurized = false;
  for (const Crack& c : scene.cracks) pressurized |= c.pressure > 0;
  if (pressurized) r.effects.push_back("crack_pressure");

  if (scene.has_flow()) {
    r.effects.push_back("flow");
    if (!scene.injections.empty()) r.effects.push_back("injection");
    if (!scene.wells.empty()) r.effects.push_back("wells");
    // Cemented: casing held, the wellbore particles' bonds unbreakable (the cement sheath),
    // fluid only at the perforations; open hole: the whole wellbore wall takes fluid.
    const auto cemented = [](const Scene::Well& w) { return w.cemented; };
    if (std::any_of(scene.wells.begin(), scene.wells.end(), cemented))
      r.effects.push_back("cemented_wellbore");
    if (!std::all_of(scene.wells.begin(), scene.wells.end(), cemented))
      r.effects.push_back("open_hole_wellbore");
    for (const Scene::Well& w : scene.wells)
      if (w.equal_split) {
        r.effects.push_back("equal_rate_split");
        break;
      }
    // Pressurised cracks keep their full pressure; the injection drives the run.
    m.f_ext.setZero();
    for (const CrackResult& cr : r.cracks)
      add_crack_pressure(m, cr.crack, cr.cuts, cr.crack.pressure);
    detail::run_coupled(scene, m, *solver, u, r, timer);
  } else {
    auto sc = timer.scope("mechanics");
    common::Progress progress("load step", scene.load_steps);
    for (int step = 1; step <= scene.load_steps; ++step) {
      const double t = static_cast<double>(step) / scene.load_steps;  // load fraction
      m.f_ext.setZero();
      for (std::size_t k = 0; k < m.tethers.size(); ++k)
        m.tethers[k].target = full_tethers[k].target * t;
      for (const CrackResult& cr : r.cracks)
        add_crack_pressure(m, cr.crack, cr.cuts, cr.crack.pressure * t);
      const BreakStats bs = equilibrate_and_break(m, *solver, u, t, scene.breaking, r.events);
      if (bs.hit_limit)
        spdlog::warn("load step {}: stopped after {} breaks (mechanics.max_breaks_per_step)", step,
                     bs.breaks);
      if (!bs.last.converged)
        throw common::RunError(
            fmt::format("load step {}: mechanics did not converge (relative residual {:.3g})", step,
                        bs.last.residual));
      r.final_residual = bs.last.residual;
      if (scene.snapshot_every > 0 &&
          (step % scene.snapshot_every == 0 || step == scene.load_steps))
        r.snapshots.push_back(detail::take_snapshot(m, u, t));
      progress.update(step, fmt::format("{} bonds broken", r.events.size()));
    }
    progress.finish();
  }
  if (m.contacts_enabled) r.effects.push_back("contacts");
  for (CrackResult& cr : r.cracks) cr.opening = crack_opening(m, cr.crack, cr.cuts, u);
  r.bond_state = m.state;
  r.break_time = m.break_time;
  r.break_mode = m.break_mode;
  r.u = u;
  r.mean_stress = particle_mean_stress(m, u);
  const double total =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  // summary.json (INTERFACES.md)
  nlohmann::json& j = r.summary;
  j = common::summary_header(scene.seed, scene.text);
  j["scene_file"] = scene.file;
  j["particles"] = r.packing.size();
  j["bonds"] = r.packing.bonds.size();
  long broken = 0;
  for (auto st : m.state) broken += st == BondState::kBroken;
  j["broken_bonds"] = broken;
  j["events"] = r.events.size();
  j["porosity"] = r.packing.porosity;
  j["coordination"] = r.packing.coordination;
  j["effects"] = r.effects;
  nlohmann::json timing = nlohmann::json::object();
  for (const auto& [name, sec] : timer.all()) timing[name] = sec;
  if (!scene.has_flow()) timing["flow"] = 0.0;  // no flow lattice: built and run only when present
  timing["total"] = total;
  j["timing_s"] = timing;
  j["elastic"] = {{"plane_strain_modulus_Pa", r.calibration.measured.plane_strain_modulus},
                  {"poisson_ratio", r.calibration.measured.poisson_ratio},
                  {"target_plane_strain_modulus_Pa", r.calibration.target_modulus},
                  {"target_poisson_ratio", r.calibration.target_poisson},
                  {"poisson_reachable", r.calibration.poisson_reachable},
                  {"beam_modulus_Pa", r.calibration.params.beam_E},
                  {"beam_shear_ratio", r.calibration.params.shear_ratio}};
  j["solver"] = solver->name();
  j["final_relative_residual"] = r.final_residual;
  if (std::find(r.effects.begin(), r.effects.end(), "in_situ_stress") != r.effects.end()) {
    j["in_situ_stress_Pa"] = {{"s_hmin", r.in_situ_stress[0]}, {"s_hmax", r.in_situ_stress[1]}};
    j["in_situ_overstressed_bonds"] = r.in_situ_overstressed_bonds;
    j["in_situ_breaks"] = r.in_situ_breaks;
  }
  j["intact_margin_bonds"] = r.intact_margin_bonds;
  j["wellbores"] = nlohmann::json::array();
  for (const WellboreSeries& w : r.wellbores) {
    const double peak =
        w.pressure.empty() ? 0.0 : *std::max_element(w.pressure.begin(), w.pressure.end());
    const Breakdown bd = find_breakdown(w.time, w.pressure);
    j["wellbores"].push_back({{"name", w.name},
                              {"breakdown_pressure_Pa", bd.pressure},
                              {"breakdown_time_s", bd.time},
                              {"peak_pressure_Pa", peak},
                              {"final_pressure_Pa", w.pressure.empty() ? 0.0 : w.pressure.back()},
                              {"injected_volume_m3", w.injected}});
    nlohmann::json& jw = j["wellbores"].back();
    for (std::size_t c = 0; c < w.cluster_names.size(); ++c) {
      double vol = 0;
      for (std::size_t k = 0; k < w.cluster_rate[c].size(); ++k)
        vol += w.cluster_rate[c][k] * (w.time[k] - (k ? w.time[k - 1] : 0.0));
      jw["clusters"].push_back({{"name", w.cluster_names[c]}, {"volume_taken_m3", vol}});
    }
  }
  if (scene.has_flow()) {
    j["mass_balance_relative_error"] = r.max_mass_balance_error;
    j["mass_balance_cumulative_relative_error"] = r.cumulative_mass_balance_error;
    j["flow_steps"] = r.flow_steps;
    j["time_step_cuts"] = r.time_step_cuts;
    j["unstable_bursts"] = r.unstable_bursts;
    j["coupling_passes"] = r.coupling_passes;            // flow solve + mechanics solve pairs
    j["coupling_unconverged"] = r.coupling_unconverged;  // rounds above the tolerance
    j["loose_particles"] = r.loose_particles;  // no fluid force: no intact path to held rock
    j["relaxation_fallbacks"] = r.relaxation_fallbacks;
    j["mechanics_solves"] = r.mechanics_solves;          // equilibrium solves of the coupled run
    j["mechanics_passes"] = r.mechanics_passes;          // their factor solves
    j["flow_factorizations"] = r.flow_factorizations;    // numeric, of the flow matrix
    j["flow_rank1_columns"] = r.flow_rank1_columns;      // factor updates instead
    j["flow_refinements"] = r.flow_refinements;          // refinement solves
    j["flow_stale_fallbacks"] = r.flow_stale_fallbacks;  // stale factor failed: refactored
    j["flow_extra_refinements"] = r.flow_extra_refinements;  // balance above 1e-10: refined on
    j["flow_update_fallbacks"] = r.flow_update_fallbacks;    // non-finite: refactored
    j["coupling_fallbacks"] = r.coupling_fallbacks;          // IQN-ILS passes that relaxed instead
    j["coupling_restarts"] = r.coupling_restarts;            // histories dropped: restart_stagnant
    if (!r.pore_pressure.empty()) {
      const auto [lo, hi] = std::minmax_element(r.pore_pressure.begin(), r.pore_pressure.end());
      j["final_pore_pressure_min_Pa"] = *lo;  // suction shows here without fluid.cavitation
      j["final_pore_pressure_max_Pa"] = *hi;
    }
    if (scene.cavitation)
      j["cavitation"] = {
          {"pressure_Pa", scene.cavitation_pressure},
          {"final_cavity_m3", std::accumulate(r.pore_cavity.begin(), r.pore_cavity.end(), 0.0)},
          {"max_cavitated_pores", r.cavitated_pores_max},
          {"flow_solves", r.cavitation_solves},
          {"unsettled_solves", r.cavitation_unsettled}};
    j["end_time_s"] = r.end_time;
    j["stop_reason"] = r.stop_reason.empty() ? "end of the scene's time" : r.stop_reason;
  }
  j["fractures"] = detail::fracture_summary(scene, r, m, u);
  nlohmann::json cracks = nlohmann::json::array();
  for (const CrackResult& cr : r.cracks) {
    double wmax = 0;
    for (double w : cr.opening) wmax = std::max(wmax, w);
    cracks.push_back({{"center_m", {cr.crack.cx, cr.crack.cy}},
                      {"half_length_m", cr.crack.half_length},
                      {"pressure_Pa", cr.crack.pressure},
                      {"cut_bonds", cr.cuts.size()},
                      {"max_opening_m", wmax},
                      {"sneddon_max_opening_m", 4 * cr.crack.pressure * cr.crack.half_length /
                                                    r.calibration.measured.plane_strain_modulus}});
  }
  j["cracks"] = cracks;
  return r;
}

namespace {
std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "request_stop runs in a signal handler");
}  // namespace

void request_stop(int signal) noexcept {
  g_stop_signal.store(signal, std::memory_order_relaxed);
}
int stop_requested() noexcept {
  return g_stop_signal.load(std::memory_order_relaxed);
}

RunResult run_to_folder(const Scene& scene, const std::string& out_dir, const RunOptions& opt) {
  RunResult r = simulate(scene, opt);
  common::OutputDir out(out_dir);
  const auto t0 = std::chrono::steady_clock::now();
  write_outputs(scene, r, out.path("result.h5"), out.path("result.xdmf"), "result.h5");
  // The output phase: result.h5 and result.xdmf (summary.json itself is a few kB).
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json& timing = r.summary["timing_s"];
  timing["output"] = secs;
  timing["total"] = timing.value("total", 0.0) + secs;
  common::write_json_atomic(out.path("summary.json"), r.summary);
  out.commit();
  spdlog::info("wrote {}/result.h5, result.xdmf, summary.json", out_dir);
  return r;
}

}  // namespace fracsim
