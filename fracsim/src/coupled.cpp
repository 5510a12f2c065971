// The coupled hydraulic-fracturing loop (DESIGN 3.4-3.5, seed 2.4.5), run only when the
// scene injects fluid: per time step, solve the flow on the conjugate lattice, push the
// particles with the pore pressures, equilibrate and break bonds, update the apertures.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "common/disjoint_sets.hpp"
#include "common/error.hpp"
#include "fracsim/coupling.hpp"
#include "fracsim/flow_lattice.hpp"
#include "fracsim/run.hpp"

namespace fracsim::detail {

static double pair_opening(const Model& m, int i, int j, const Eigen::VectorXd& u) {
  const Packing& p = m.packing();
  const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i], len = std::hypot(dx, dy);
  return (dx * (u[3 * j] - u[3 * i]) + dy * (u[3 * j + 1] - u[3 * i + 1])) / len;
}

// Apertures of the flow lattice from the mechanics. A broken (or pre-cut) bond's throat is
// a fracture with the pair's opening as aperture. An unbonded pair is a void between the
// discs, not a crack: it opens as a fracture only where a crack passes, i.e. when the pair
// separates and one of its pores is part of the crack (touches a broken bond, or is
// reached that way through such a void, up to kVoidLayers voids deep), and only if that
// crack holds fluid (reaches a natural fracture, a cut notch or one of wet_pores). A
// straight crack crosses triangles whose crossed edges are both unbonded (pairs whose gap
// exceeded the bonding distance); without that reach the crack's flow path would stop
// there (measured: a rigidly opened straight crack carried 1e-7 of its parallel-plate
// flow). Elsewhere unbonded pairs carry matrix flow only, so the elastic opening of voids
// far from cracks does not fake conductance in a tight matrix. A bond that breaks away from
// the wet cracks (next to a wall, or where a growing fracture moves the stress) keeps its
// own throat open but no voids: their volume could only come from the compressibility of
// the few pores around them (measured: -240 MPa of suction at a wall of a 21 000-disc
// six-cluster scene, which pulled the discs there together and squeezed a loose disc 46 m
// out of place). Two stricter rules were measured and rejected on the toughness KGD scene
// (kgd.yaml): such cracks dry altogether (matrix flow only) let the crack run away, more
// than 50 breaks per step from t = 450 s; voids opened only next to wet cracks (not ones
// that would join a dry crack to a wet one) held the crack at 2.1 m with p +160%.
std::vector<char> update_apertures(const Model& m, const Eigen::VectorXd& u, FlowLattice& lat,
                                   const std::vector<int>& throat_bond,
                                   const std::vector<int>& wet_pores, std::vector<char>* keep_open,
                                   const std::vector<char>* loose, double loose_aperture) {
  constexpr int kVoidLayers = 3;
  const int nt = lat.throats();
  const bool any_loose = loose && loose_aperture > 0 &&
                         static_cast<int>(loose->size()) == m.particles() &&
                         std::any_of(loose->begin(), loose->end(), [](char c) { return c; });
  auto at_loose = [&](int t) {
    return any_loose && ((*loose)[lat.throat(t).i] || (*loose)[lat.throat(t).j]);
  };
  auto bond_broken = [&](int t) {
    const int b = throat_bond[t];
    return b >= 0 && m.state[b] != BondState::kIntact;
  };
  auto broken = [&](int t) { return bond_broken(t) || at_loose(t); };
  std::vector<char> pore_cracked(lat.pores(), 0), void_open(nt, 0);
  const bool keep = keep_open && static_cast<int>(keep_open->size()) == nt;
  for (int t = 0; t < nt; ++t)
    if (broken(t) || (keep && (*keep_open)[t] && throat_bond[t] < 0)) {
      if (!broken(t)) void_open[t] = 1;
      pore_cracked[lat.throat(t).a] = 1;
      pore_cracked[lat.throat(t).b] = 1;
    }
  for (int layer = 0; layer < kVoidLayers; ++layer) {
    std::vector<int> reached;
    for (int t = 0; t < nt; ++t) {
      const Throat& th = lat.throat(t);
      if (throat_bond[t] >= 0 || void_open[t] || !(pore_cracked[th.a] || pore_cracked[th.b]))
        continue;
      if (!(pair_opening(m, th.i, th.j, u) > 0)) continue;
      void_open[t] = 1;
      reached.push_back(pore_cracked[th.a] ? th.b : th.a);
    }
    if (reached.empty()) break;
    for (int k : reached) pore_cracked[k] = 1;
  }
  // Which cracks (joined through broken throats and open voids) hold fluid; the voids of
  // the others close again.
  std::vector<char> wet(nt, 0);
  {
    common::DisjointSets cracks(lat.pores());
    for (int t = 0; t < nt; ++t)
      if (broken(t) || void_open[t]) cracks.join(lat.throat(t).a, lat.throat(t).b);
    std::vector<char> wet_root(lat.pores(), 0);
    for (int t = 0; t < nt; ++t)
      if (throat_bond[t] >= 0 && m.state[throat_bond[t]] == BondState::kNatural)
        wet_root[cracks.find(lat.throat(t).a)] = 1;
    for (int k : wet_pores) wet_root[cracks.find(k)] = 1;
    for (int t = 0; t < nt; ++t) {
      const bool joined = wet_root[cracks.find(lat.throat(t).a)];
      if (void_open[t] && !joined) void_open[t] = 0;
      wet[t] = joined && (broken(t) || void_open[t]);
      if (keep && void_open[t] && wet[t]) (*keep_open)[t] = 1;
    }
  }
  // Which throats carry the crack, then each one's aperture and length along the crack.
  const Packing& p = m.packing();
  std::vector<char> in_crack(nt, 0);
  for (int t = 0; t < nt; ++t) in_crack[t] = broken(t) || void_open[t];
  // Where the crack crosses a pair: its contact point on the line between the centres.
  auto contact = [&](int t, double& x, double& y) {
    const Throat& th = lat.throat(t);
    const double f = p.r[th.i] / (p.r[th.i] + p.r[th.j]);
    x = p.x[th.i] + f * (p.x[th.j] - p.x[th.i]);
    y = p.y[th.i] + f * (p.y[th.j] - p.y[th.i]);
  };
  // The crack's local direction at each of its throats: the principal axis of the contact
  // points of the crack throats within kReach mean particle diameters (a least-squares line
  // through them; it smooths the zig-zag of the crossings about the crack's line).
  constexpr double kReach = 2.5;
  double rsum = 0;
  for (double r : p.r) rsum += r;
  const double reach = kReach * 2 * rsum / std::max<std::size_t>(1, p.size());
  std::vector<int> crack_throats;
  std::vector<double> cxs(nt), cys(nt);
  for (int t = 0; t < nt; ++t)
    if (in_crack[t]) {
      contact(t, cxs[t], cys[t]);
      // The throats around a loose grain are in the crack for its flow, not for its line.
      if (bond_broken(t) || void_open[t]) crack_throats.push_back(t);
    }
  std::unordered_map<std::uint64_t, std::vector<int>> grid;
  auto key = [](long long gx, long long gy) {  // unsigned: no shift of a negative value
    return (static_cast<std::uint64_t>(gx) << 32) ^
           static_cast<std::uint64_t>(static_cast<std::uint32_t>(gy));
  };
  auto index = [&](double v) { return static_cast<long long>(std::floor(v / reach)); };
  for (int t : crack_throats) grid[key(index(cxs[t]), index(cys[t]))].push_back(t);
  for (int t = 0; t < nt; ++t) {
    const Throat& th = lat.throat(t);
    if (!in_crack[t]) {
      if (lat.is_open(t)) lat.close(t);
      lat.set_free_aperture(t, 0);
      continue;
    }
    // The aperture is the pair's relative displacement normal to the local crack, and the
    // throat stands for the crack length between its pores measured along it. (The pair's
    // separation along its own line, the seed's "separation distance", gives w cos(theta)
    // for a pair at theta to the crack normal, and the flow falls with cos^3: measured, a
    // rigidly opened straight crack then carried 3% of its parallel-plate flow.)
    const double x0 = cxs[t], y0 = cys[t];
    double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
    int n = 0;
    const long long gx = index(x0), gy = index(y0);
    for (long long dxc = -1; dxc <= 1; ++dxc)
      for (long long dyc = -1; dyc <= 1; ++dyc) {
        const auto it = grid.find(key(gx + dxc, gy + dyc));
        if (it == grid.end()) continue;
        for (int o : it->second) {
          const double qx = cxs[o] - x0, qy = cys[o] - y0;
          if (qx * qx + qy * qy > reach * reach) continue;
          sx += qx, sy += qy, sxx += qx * qx, sxy += qx * qy, syy += qy * qy, ++n;
        }
      }
    const double ex = p.x[th.j] - p.x[th.i], ey = p.y[th.j] - p.y[th.i];
    const double len = std::hypot(ex, ey);
    double tx = -ey / len, ty = ex / len;  // fallback: normal to the pair
    if (n >= 3) {
      const double mx = sx / n, my = sy / n;
      const double cxx = sxx / n - mx * mx, cxy = sxy / n - mx * my, cyy = syy / n - my * my;
      // Major eigenvector of [[cxx, cxy], [cxy, cyy]].
      const double ang = 0.5 * std::atan2(2 * cxy, cxx - cyy);
      if (cxx + cyy > 0) tx = std::cos(ang), ty = std::sin(ang);
    }
    double nx = -ty, ny = tx;
    if (nx * ex + ny * ey < 0) nx = -nx, ny = -ny;  // from i towards j
    const double jx = u[3 * th.j] - u[3 * th.i], jy = u[3 * th.j + 1] - u[3 * th.i + 1];
    const double open = std::max(0.0, nx * jx + ny * jy);
    if (!lat.is_open(t) || lat.aperture(t) != open) lat.set_aperture(t, open);
    lat.set_fracture_direction(t, tx, ty);
    lat.set_free_aperture(t, at_loose(t) ? loose_aperture : 0.0);
  }
  return wet;
}

namespace {

// A well at run time: its wellbore particles and pores, its clusters' perforation pores,
// the stage pumping now and the flow group (one pressure unknown) that stage feeds.
struct ClusterRt {
  std::vector<int> pores;  // the perforation notch's pores
  int stage = 0;
  double vfrac_ref = 0;  // fracture volume of its pores at the start of the step
  double taken = 0;      // what it took in the last flow solve (m^3/s)
  int group = -1;        // the flow group its pores are linked into while it pumps
};
struct WellRt {
  const Scene::Well* w = nullptr;
  std::vector<int> particles;   // the wellbore
  std::vector<int> wall_pores;  // pores with a wellbore particle as vertex
  std::vector<ClusterRt> clusters;
  int stage = -1;           // pumping now (-1: none)
  std::vector<int> groups;  // flow groups of the stage pumping now: one, or one per cluster
  bool in_groups(int g) const {
    return g >= 0 && std::find(groups.begin(), groups.end(), g) != groups.end();
  }
  std::size_t series = 0;  // index into RunResult::wellbores
};

// Stage of well w pumping at time t (-1: none).
int active_stage(const Scene::Well& w, double t) {
  for (std::size_t k = 0; k < w.stages.size(); ++k)
    if (w.stages[k].start <= t && t < w.stages[k].end) return static_cast<int>(k);
  return -1;
}

// The direct solver's contact active set can cycle when many pairs touch at once (a
// crack running through a block); its answer then keeps a residual. This wrapper hands
// such a state to the damped relaxation solver, which treats contacts unilaterally at
// every sweep, starting from the direct solution, to the direct solver's residual limit.
class WithRelaxationFallback final : public MechanicsSolver {
 public:
  explicit WithRelaxationFallback(MechanicsSolver& primary) : primary_(primary) {
    RelaxationOptions o;
    o.tolerance = 1e-6;
    o.max_sweeps = 400000;
    relax_ = make_relaxation_solver(o);
  }
  std::string name() const override { return primary_.name(); }
  SolveStats solve(const Model& m, Eigen::VectorXd& u) override {
    SolveStats st = primary_.solve(m, u);
    ++solves;
    passes += st.iterations;
    if (st.converged || primary_.name() == "relaxation") return st;
    ++fallbacks;
    const SolveStats rs = relax_->solve(m, u);
    spdlog::info(
        "mechanics: direct solve left residual {:.3g}; relaxation from it reached "
        "{:.3g} in {} sweeps",
        st.residual, rs.residual, rs.iterations);
    st.residual = rs.residual;
    st.converged = rs.converged;
    st.iterations += rs.iterations;
    return st;
  }
  long fallbacks = 0, solves = 0, passes = 0;

 private:
  MechanicsSolver& primary_;
  std::unique_ptr<MechanicsSolver> relax_;
};

}  // namespace

void run_coupled(const Scene& scene, Model& m, MechanicsSolver& primary_solver, Eigen::VectorXd& u,
                 RunResult& r, common::PhaseTimer& timer) {
  WithRelaxationFallback solver(primary_solver);
  FlowParams fp;
  fp.viscosity = scene.viscosity;
  fp.thickness = scene.thickness;
  fp.fluid_compressibility = scene.fluid_compressibility;
  fp.rock_compressibility = scene.rock_compressibility;
  fp.porosity = scene.porosity;
  fp.permeability = scene.permeability;
  fp.residual_aperture = scene.residual_aperture;
  fp.cavitation = scene.cavitation;
  fp.cavitation_pressure = scene.cavitation_pressure;
  std::unique_ptr<FlowLattice> lat;
  {
    auto sc = timer.scope("flow_setup");
    lat = std::make_unique<FlowLattice>(r.packing, fp);
  }
  spdlog::info("flow lattice: {} pores, {} throats", lat->pores(), lat->throats());
  std::vector<int> throat_bond(lat->throats());
  for (int t = 0; t < lat->throats(); ++t) throat_bond[t] = lat->throat(t).bond;
  FlowSolverOptions fso;
  fso.stale_tolerance = scene.flow_stale_factor;
  FlowSolver fs(*lat, fso);
  std::vector<int> source_pores;
  for (std::size_t k = 0; k < scene.injections.size(); ++k) {
    const auto& inj = scene.injections[k];
    const int pore = lat->locate(inj.x, inj.y);
    fs.set_injection(pore, inj.rate);
    source_pores.push_back(pore);
    WellboreSeries w;
    w.name = fmt::format("injection{}", k);
    w.x = inj.x;
    w.y = inj.y;
    r.wellbores.push_back(w);
  }
  for (const auto& inj : scene.injections)
    r.sources.push_back({r.wellbores[&inj - scene.injections.data()].name, inj.x, inj.y});

  // Wells (DESIGN 3.5).
  std::vector<WellRt> wells;
  const Packing& pk = r.packing;
  for (const Scene::Well& w : scene.wells) {
    WellRt wr;
    wr.w = &w;
    std::vector<char> is_well(pk.size(), 0);
    wr.particles = discs_near_segment(pk, w.x0, w.y0, w.x1, w.y1, w.radius);
    for (int i : wr.particles) is_well[i] = 1;
    if (wr.particles.empty())
      throw common::InputError({scene.file, 0}, "wells",
                               fmt::format("well '{}': no particle lies within its radius "
                                           "{:.4g} m of its line",
                                           w.name, w.radius));
    for (int k = 0; k < lat->pores(); ++k)
      for (int v : lat->pore(k).v)
        if (is_well[v]) {
          wr.wall_pores.push_back(k);
          break;
        }
    if (w.cemented) {
      // Casing and cement: the wellbore particles are held where the in-situ stress put them.
      for (int i : wr.particles)
        for (int d = 0; d < 3; ++d)
          m.tethers.push_back({3 * i + d, u[3 * i + d], 100 * m.mean_kn()});
      // The cement sheath holds to the rock: no fluid enters except at the perforations
      // (DESIGN 3.5), so the bonds of the wellbore particles do not break (the notch cuts
      // its own). Without this a fracture could run along the casing, opening against
      // S_Hmax (measured at 10 303 discs: 10-20 m along a bottom well, at 60-100 MPa).
      for (int b = 0; b < m.bonds(); ++b) {
        Bond& bd = r.packing.bonds[b];
        if (is_well[bd.i] || is_well[bd.j]) bd.eps_c = bd.phi_c = 1e30;
      }
    } else {
      // Open hole: the fluid column does not fail (its bonds cannot break). The seed also
      // gives it a small shear stiffness; not modelled here (the bonds keep the rock's).
      for (int b = 0; b < m.bonds(); ++b) {
        Bond& bd = r.packing.bonds[b];
        if (is_well[bd.i] && is_well[bd.j]) bd.eps_c = bd.phi_c = 1e30;
      }
    }
    WellboreSeries series;
    series.name = w.name;
    series.x = 0.5 * (w.x0 + w.x1);
    series.y = 0.5 * (w.y0 + w.y1);
    for (std::size_t c = 0; c < w.clusters.size(); ++c) {
      const Scene::Cluster& cl = w.clusters[c];
      // The perforation: a notch through the well, bonds cut, its pores fed by the well.
      Crack notch;
      notch.cx = cl.x;
      notch.cy = cl.y;
      notch.half_length = 0.5 * w.perforation_length;
      notch.angle = cl.angle;
      open_crack(m, cut_bonds(r.packing, notch));
      ClusterRt crt;
      crt.stage = cl.stage;
      std::vector<char> mark(lat->pores(), 0);
      const double ex = notch.half_length * notch.tx(), ey = notch.half_length * notch.ty();
      for (int t : lat->throats_crossing(cl.x - ex, cl.y - ey, cl.x + ex, cl.y + ey))
        for (int q : {lat->throat(t).a, lat->throat(t).b})
          if (!mark[q]) mark[q] = 1, crt.pores.push_back(q);
      if (crt.pores.empty()) crt.pores.push_back(lat->locate(cl.x, cl.y));
      const std::string name = fmt::format("{}.cluster{}", w.name, c);
      series.cluster_names.push_back(name);
      series.cluster_rate.emplace_back();
      series.cluster_pressure.emplace_back();
      r.sources.push_back({name, cl.x, cl.y});
      wr.clusters.push_back(std::move(crt));
    }
    spdlog::info("well {}: {} wellbore particles ({}), {} clusters, {} stages", w.name,
                 wr.particles.size(), w.cemented ? "cemented" : "open hole", w.clusters.size(),
                 w.stages.size());
    wr.series = r.wellbores.size();
    r.wellbores.push_back(std::move(series));
    wells.push_back(std::move(wr));
  }
  if (!wells.empty()) m.contacts_enabled = true;  // perforations are open cracks
  // Switches each well to the stage pumping at time t: unlinks the previous stage's group
  // (its fractures keep their fluid), holds its fractures when the treatment is `fixed`,
  // links the new stage's perforations (and the open-hole wall) to one pressure.
  auto switch_stages = [&](double t) {
    bool changed = false;
    for (WellRt& wr : wells) {
      const int st = active_stage(*wr.w, t);
      if (st == wr.stage) continue;
      changed = true;
      if (!wr.groups.empty()) {
        for (int g : wr.groups) {
          for (int q : fs.group_pores(g)) fs.set_injection(q, 0.0);
          fs.unlink_group(g);
        }
        wr.groups.clear();
        for (ClusterRt& c : wr.clusters) c.group = -1;
        const Scene::Stage& old = wr.w->stages[wr.stage];
        if (wr.w->fixed_after_shut_in) {
          // Propped: the particles of the bonds that broke during the stage stay put.
          std::vector<char> held(pk.size(), 0);
          for (const Event& e : r.events) {
            if (e.time < old.start || e.time > old.end + 1e-12) continue;
            for (int i : {pk.bonds[e.bond].i, pk.bonds[e.bond].j})
              if (!held[i]) {
                held[i] = 1;
                for (int d = 0; d < 3; ++d)
                  m.tethers.push_back({3 * i + d, u[3 * i + d], 100 * m.mean_kn()});
              }
          }
          spdlog::info("t = {:.4g} s: well {} stage {} shut in; its fractures held (fixed)", t,
                       wr.w->name, wr.stage);
        } else {
          spdlog::info("t = {:.4g} s: well {} stage {} shut in; its fractures free", t, wr.w->name,
                       wr.stage);
        }
      }
      wr.stage = st;
      if (st < 0) continue;
      lat->set_viscosity(wr.w->stages[st].viscosity);
      if (wr.w->equal_split) {
        // Limited entry's limit: each pumping cluster its own pressure and rate / n.
        int n = 0;
        for (const ClusterRt& c : wr.clusters) n += c.stage == st;
        for (ClusterRt& c : wr.clusters) {
          if (c.stage != st) continue;
          std::vector<int> pores;
          for (int q : c.pores)
            if (fs.group_of(q) < 0) pores.push_back(q);
          if (pores.empty())
            throw common::RunError(fmt::format(
                "well {} stage {}: a cluster's perforation pores are all taken by another "
                "cluster (clusters closer than the perforation notch)",
                wr.w->name, st));
          c.group = fs.link_pores(pores);
          wr.groups.push_back(c.group);
          fs.set_injection(pores.front(), wr.w->stages[st].rate / n);
        }
        if (wr.groups.empty())
          throw common::RunError(
              fmt::format("well {} stage {}: no perforation pores to pump into", wr.w->name, st));
        spdlog::info(
            "t = {:.4g} s: well {} stage {} pumps {:.4g} m3/s, split equally over {} "
            "clusters",
            t, wr.w->name, st, wr.w->stages[st].rate, n);
        continue;
      }
      std::vector<int> pores;
      std::vector<char> mark(lat->pores(), 0);
      auto add = [&](int q) {
        if (!mark[q] && fs.group_of(q) < 0) mark[q] = 1, pores.push_back(q);
      };
      if (!wr.w->cemented)
        for (int q : wr.wall_pores) add(q);
      for (const ClusterRt& c : wr.clusters)
        if (c.stage == st)
          for (int q : c.pores) add(q);
      if (pores.empty())
        throw common::RunError(
            fmt::format("well {} stage {}: no perforation pores to pump into", wr.w->name, st));
      const int g = fs.link_pores(pores);
      wr.groups.push_back(g);
      for (ClusterRt& c : wr.clusters)
        if (c.stage == st) c.group = g;
      fs.set_injection(pores.front(), wr.w->stages[st].rate);
      spdlog::info("t = {:.4g} s: well {} stage {} pumps {:.4g} m3/s into {} pores", t, wr.w->name,
                   st, wr.w->stages[st].rate, pores.size());
    }
    return changed;
  };
  // Next stage start or end after t (stages are stepped to exactly).
  auto next_event = [&](double t) {
    double nx = scene.end_time;
    for (const WellRt& wr : wells)
      for (const Scene::Stage& st : wr.w->stages)
        for (double e : {st.start, st.end})
          if (e > t * (1 + 1e-12) + 1e-12) nx = std::min(nx, e);
    return nx;
  };
  auto well_pressure = [&](const WellRt& wr) {
    if (!wr.groups.empty()) {  // the highest of its groups (one unless split equally)
      double p = -std::numeric_limits<double>::infinity();
      for (int g : wr.groups) p = std::max(p, fs.pressure()[fs.group_pores(g).front()]);
      return p;
    }
    return wr.clusters.empty() ? fs.pressure()[wr.wall_pores.front()]
                               : fs.pressure()[wr.clusters.front().pores.front()];
  };

  auto cluster_fracture_volume = [&](const ClusterRt& c) {
    double v = 0;
    for (int q : c.pores) v += lat->fracture_volume(q);
    return v;
  };
  // What a cluster took in the flow step just solved (m^3/s): flow out of its pores into
  // pores outside the well's group, plus the growth of its pores' fracture volume and
  // compressed fluid, all at the apertures and pressures of that solve.
  auto cluster_inflow = [&](const WellRt& wr, const ClusterRt& c, const std::vector<double>& p0,
                            const std::vector<double>& cavity0, double tau) {
    double q = (cluster_fracture_volume(c) - c.vfrac_ref) / tau;
    for (int pq : c.pores) {
      q += lat->storage(pq) * (fs.pressure()[pq] - p0[pq]) / tau;
      q += (cavity0[pq] - fs.cavity()[pq]) / tau;  // a cavity the pores had, now filled
      for (int th : lat->pore_throats(pq)) {
        if (th < 0) continue;
        const Throat& tt = lat->throat(th);
        const int o = tt.a == pq ? tt.b : tt.a;
        if (wr.in_groups(fs.group_of(o)) && (!wr.w->equal_split || fs.group_of(o) == c.group))
          continue;
        if (std::find(c.pores.begin(), c.pores.end(), o) != c.pores.end()) continue;
        q += tt.a == pq ? fs.throat_flux(th) : -fs.throat_flux(th);
      }
    }
    return q;
  };

  // Particles touching the container (within r_max of its edge, or of the intact margin),
  // and those touching a wall no well touches: where a burst's breaks end the run.
  std::vector<char> at_container(m.particles(), 0), at_far_wall;
  {
    const Box& bx = scene.packing.box;
    const double gap = scene.packing.r_max;
    std::vector<std::vector<int>> well_discs;
    for (const WellRt& wr : wells) well_discs.push_back(wr.particles);
    // With domain.intact_margin the container at the walls no well lies on starts where the
    // margin's unbreakable bonds do: a disc within one diameter of the margin (a broken
    // bond can come no nearer the wall).
    const double far_gap = scene.intact_margin > 0 ? scene.intact_margin + 2 * gap : gap;
    at_far_wall = far_wall_discs(pk, bx, far_gap, well_discs, gap);
    for (int i = 0; i < m.particles(); ++i)
      at_container[i] = touched_walls(pk, bx, gap, i) != 0 || at_far_wall[i];
    // A well along a wall: its own particles are the wellbore, not the container.
    for (const WellRt& wr : wells)
      for (int i : wr.particles) at_container[i] = 0;
  }

  // A displacement larger than half the domain is no equilibrium of rock: say which
  // particle, where, how many intact bonds it keeps. A particle at the container thrown out
  // that way is a fracture arriving there in an unstable burst (time.stop_at_boundary): the
  // caller rolls the step back and ends the run. Elsewhere the step is rolled back and
  // retried shorter, as for a mechanics solve that did not converge (measured: a 41 213-disc
  // six-cluster run threw a disc hanging by one bond 128 m at t = 78.7 s, 0.6 m from the
  // right wall), and the run fails only at the smallest step.
  const double u_limit = 0.5 * std::min(scene.packing.box.width, scene.packing.box.height);
  // Which particles are broken loose (loose_particles below, refreshed with the fluid forces).
  std::vector<char> loose_cache(m.particles(), 0);
  // The pieces the intact bonds join (loose_particles below; a thrown particle's message).
  auto intact_pieces = [&] {
    common::DisjointSets pieces(m.particles());
    for (int b = 0; b < m.bonds(); ++b)
      if (m.state[b] == BondState::kIntact) pieces.join(pk.bonds[b].i, pk.bonds[b].j);
    return pieces;
  };
  long loose_count_logged = 0;
  int container_particle = -1;
  std::string displacement_reason;
  auto check_displacements = [&](double time, double step, double smallest, const char* after) {
    int worst = -1;
    double umax = 0;
    for (int i = 0; i < m.particles(); ++i) {
      const double d = std::hypot(u[3 * i], u[3 * i + 1]);
      if (!(d <= umax)) umax = d, worst = i;
    }
    if (worst < 0 || umax <= u_limit) return false;
    if (scene.stop_at_boundary && at_container[worst] && std::isfinite(umax)) {
      container_particle = worst;
      displacement_reason = "a particle at the container was thrown out";
      return true;
    }
    int intact = 0;
    for (int b = 0; b < m.bonds(); ++b)
      if (m.state[b] == BondState::kIntact && (pk.bonds[b].i == worst || pk.bonds[b].j == worst))
        ++intact;
    // The thrown particle's piece: its size, and whether it is the largest (held as such).
    common::DisjointSets pieces = intact_pieces();
    std::vector<int> size(m.particles(), 0);
    for (int i = 0; i < m.particles(); ++i) ++size[pieces.find(i)];
    const int piece = pieces.find(worst);
    const bool largest = *std::max_element(size.begin(), size.end()) == size[piece];
    const std::string what = fmt::format(
        "after the {} solve particle {} (at ({:.4g}, {:.4g}) m) moved {:.3g} m, more than half "
        "the domain; it keeps {} intact bond(s) and is {}",
        after, worst, pk.x[worst], pk.y[worst], umax, intact,
        loose_cache[worst]
            ? "broken loose (no intact path to held rock, no fluid force)"
            : fmt::format(
                  "held by the rock (a piece of {} particles{})", size[piece],
                  largest ? ", the largest: held by the walls and contacts" : ", tethered"));
    if (step <= smallest)
      throw common::RunError(fmt::format(
          "t = {:.6g} s: {}; the mechanics lost its equilibrium even at the smallest time step "
          "{:.3g} s",
          time, what, step));
    displacement_reason = what;
    return true;
  };
  // Pieces of rock broken loose: particles whose intact bonds no longer connect them to a
  // piece that is held (a tether or the largest piece; not a wall: walls only push, and a
  // loose disc at the top wall was pushed 7e4 m out of a 21 000-disc run). Nothing
  // but the weak anchor springs would resist the fluid's push on them, so a pressure
  // difference across a loose grain would send it metres away (measured: a 21 000-disc
  // six-cluster run reached a throat conductance of 4e38 and a singular flow matrix). A
  // loose grain is carried by the fluid and carries no load: it takes no fluid force.
  // Nor does it seal the fluid in: its throats conduct at least as a fracture of
  // flow.loose_grain_aperture (update_apertures). Before, the pores among loose grains
  // were squeezed with nothing to push back (measured at 2 576 discs: 1.5-4 GPa among the
  // loose discs of a damage zone; at 10 303 discs, packing 14, a 745 MPa wellbore).
  // It is held loosely where it broke loose instead: a tether of kLooseTether times the
  // mean bond stiffness. Contacts are frictionless, so a loose disc slides along them with
  // only the weak anchor against it (measured: a 41 213-disc six-cluster run threw a loose
  // disc 128 m at t = 78.7 s, at every step down to the smallest; the same force against
  // 1e5 times that anchor would move it 1.3 mm, an estimate, not measured). A stiff tether
  // turns loose rock into fixed obstacles (measured on
  // the sequential-stage block of stability_wells, fixed shut-in: at 1 bond stiffness a
  // burst broke 500 bonds and left 191 discs loose; at 1e-2, 1e-3, 1e-4 and 1e-5 the runs
  // broke 60-125 bonds with 5-16 loose, like the anchor alone). Recomputed at every call
  // (one pass over the bonds; a cache keyed by the number of breaks went stale when a
  // rejected step was redone with other breaks); a rejected step drops its tethers.
  constexpr double kLooseTether = 1e-4;
  std::vector<char> loose_tethered(m.particles(), 0);
  auto loose_particles = [&]() -> const std::vector<char>& {
    const int n = m.particles();
    common::DisjointSets pieces = intact_pieces();
    auto find = [&](int i) { return pieces.find(i); };
    std::vector<int> size(n, 0);
    std::vector<char> held(n, 0);
    for (int i = 0; i < n; ++i) ++size[find(i)];
    for (const Tether& t : m.tethers)
      if (!loose_tethered[t.dof / 3]) held[find(t.dof / 3)] = 1;
    int largest = 0;
    for (int i = 0; i < n; ++i)
      if (size[i] > size[largest]) largest = i;
    held[largest] = 1;
    long count = 0;
    for (int i = 0; i < n; ++i) {
      loose_cache[i] = !held[find(i)];
      count += loose_cache[i];
      if (loose_cache[i] && !loose_tethered[i]) {
        loose_tethered[i] = 1;
        const double loose_k = kLooseTether * m.mean_kn();
        const double r2 = pk.r[i] * pk.r[i];
        for (int d = 0; d < 3; ++d)
          m.tethers.push_back({3 * i + d, u[3 * i + d], (d == 2 ? r2 : 1.0) * loose_k});
      }
    }
    if (count > loose_count_logged) {
      spdlog::info("{} particle(s) broken loose: no fluid force, weakly tethered", count);
      loose_count_logged = count;
    }
    r.loose_particles = count;
    return loose_cache;
  };

  // Pores that hold fluid from the start: point sources, perforations, open-hole walls.
  std::vector<int> wet_pores = source_pores;
  for (const WellRt& wr : wells) {
    for (const ClusterRt& c : wr.clusters)
      wet_pores.insert(wet_pores.end(), c.pores.begin(), c.pores.end());
    if (!wr.w->cemented)
      wet_pores.insert(wet_pores.end(), wr.wall_pores.begin(), wr.wall_pores.end());
  }
  // The flow lattice's apertures from displacements uu (update_apertures), with the grains
  // broken loose conducting (flow.loose_grain_aperture).
  bool loose_grain_flow = false;  // it acted: a grain was loose when apertures were set
  auto apertures = [&](const Eigen::VectorXd& uu, std::vector<char>* keep = nullptr) {
    if (!(scene.flow_loose_grain_aperture > 0))
      return update_apertures(m, uu, *lat, throat_bond, wet_pores, keep);
    const std::vector<char>& loose = loose_particles();
    loose_grain_flow = loose_grain_flow || r.loose_particles > 0;
    return update_apertures(m, uu, *lat, throat_bond, wet_pores, keep, &loose,
                            scene.flow_loose_grain_aperture);
  };
  std::vector<char> wet = apertures(u);
  {
    // Pores start at 0, those of a crack filled before pumping at its fluid pressure.
    std::vector<double> p0(lat->pores(), 0.0);
    for (const CrackResult& cr : r.cracks)
      if (cr.crack.fluid_pressure > 0)
        for (const CrackCut& cut : cr.cuts)
          if (const int th = lat->throat_of_bond(cut.bond); th >= 0) {
            p0[lat->throat(th).a] = cr.crack.fluid_pressure;
            p0[lat->throat(th).b] = cr.crack.fluid_pressure;
          }
    fs.set_pressure(p0);
  }

  const Eigen::VectorXd f_mech = m.f_ext;  // crack pressures, if any (held constant)
  // The external load: the crack pressures plus the fluid forces of pore pressures `pr` on
  // every particle still held to the rock.
  auto apply_fluid_forces = [&](const std::vector<double>& pr) {
    const std::vector<double> ff = lat->fluid_forces(pr);
    m.f_ext = f_mech;
    const std::vector<char>& loose = loose_particles();
    for (int i = 0; i < m.particles(); ++i) {
      if (loose[i]) continue;
      m.f_ext[3 * i] += ff[2 * i] / scene.thickness;
      m.f_ext[3 * i + 1] += ff[2 * i + 1] / scene.thickness;
    }
  };
  if (r.in_situ_overstressed_bonds > 0) {
    // The rock settles under its in-situ stress before pumping: the bonds that stress takes
    // past the criterion break at t = 0, with the cascade they start, and the pumping
    // starts from that equilibrium. (Measured, full-resolution chapter 3 scenes, packing
    // seed 11: at S_hmin/S_Hmax = 43.2/48 MPa one bond at the right wall, failure index
    // 1.16, started a cascade of 69 breaks there in the first step, which the burst rule
    // took for a fracture at the container and ended the run at t = 0.008 s, no fluid yet.)
    auto sc = timer.scope("breaking");
    const std::size_t before = r.events.size();
    const BreakStats bs = equilibrate_and_break(m, solver, u, 0.0, scene.breaking, r.events);
    if (!bs.last.converged)
      throw common::RunError(fmt::format(
          "settling under the in-situ stress: mechanics did not converge (relative residual "
          "{:.3g})",
          bs.last.residual));
    r.in_situ_breaks = static_cast<long>(r.events.size() - before);
    if (r.in_situ_breaks > 0) r.effects.push_back("in_situ_settling");
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (std::size_t e = before; e < r.events.size(); ++e) {
      x0 = std::min(x0, r.events[e].x), x1 = std::max(x1, r.events[e].x);
      y0 = std::min(y0, r.events[e].y), y1 = std::max(y1, r.events[e].y);
    }
    spdlog::warn(
        "in-situ stress: the rock settled with {} break(s) at t = 0 (x {:.4g}..{:.4g}, y "
        "{:.4g}..{:.4g} m) before pumping",
        r.in_situ_breaks, x0, x1, y0, y1);
  }
  if (std::any_of(fs.pressure().begin(), fs.pressure().end(), [](double v) { return v != 0; })) {
    // A crack filled before pumping pushes on its faces from the start: the state the first
    // step starts from is the equilibrium under that fluid, as every later step starts from
    // the equilibrium under its start pressures (otherwise the first step's coupling finds
    // its start already a fixed point, and the closing flow solve then sees the faces move:
    // measured, 4.89 MPa after 0.1 s in a notch filled at 5 MPa in a block confined at 5 MPa).
    auto sc = timer.scope("mechanics");
    apply_fluid_forces(fs.pressure());
    const SolveStats st = solver.solve(m, u);
    if (!st.converged)
      throw common::RunError(fmt::format(
          "the equilibrium under the fluid of the filled cracks did not converge (relative "
          "residual {:.3g})",
          st.residual));
    m.f_ext = f_mech;
    apertures(u);
    fs.set_pressure(fs.pressure(), fs.cavity());  // that state's fracture volumes: the reference
  }
  double t = 0, dt = std::min(scene.time_step, scene.end_time);
  const double min_dt = scene.time_step * 1e-6;
  long step = 0;
  double injected_total = 0, stored_total = 0, fracture_total = 0, leaked_total = 0;
  double cavity_total = 0;
  common::Progress progress("time step", -1);
  FixedPointAccelerator accel(scene.coupling_acceleration, scene.coupling_relaxation, 30,
                              scene.coupling_restart_stagnant);
  double burst_time = -1;  // start of the step last cut for too many breaks, and how often
  int burst_cuts = 0;
  // The pressure the accepted displacements balance, where the step before ended unconverged
  // (empty otherwise: a converged step's closing pressure is within the coupling tolerance of
  // it). Such a step ends at its best iterate, whose closing flow solve answered with a
  // pressure up to tens of percent away; started from that pressure, the next step's first
  // mechanics solve moved the rock as no iterate had (measured: the 4 m crushing block with
  // mechanics.burst_bonds_per_solve 16, at t = 0.2675 s: 134 wet throats closed to 44, the
  // fluid squeezed to 1.6e5 MPa, a disc thrown 5 m at every cut down to the smallest step).
  std::vector<double> p_mech_carry;
  // The stop reason of an interrupted run (request_stop; the unfinished step rolled back).
  auto interrupted = [&](int sig) {
    r.stop_reason = fmt::format(
        "interrupted by signal {} at t = {:.6g} s of the scene's {:.6g} s (the step under way "
        "was rolled back; the outputs hold the steps accepted before)",
        sig, t, scene.end_time);
    spdlog::warn("{}", r.stop_reason);
  };
  while (t < scene.end_time * (1 - 1e-12)) {
    if (const int sig = stop_requested()) {
      interrupted(sig);
      break;
    }
    if (switch_stages(t)) dt = std::min(dt, scene.time_step);  // start a stage gently
    dt = std::min(dt, next_event(t) - t);
    // Flow and mechanics iterated within the step (seed 2.4.5, DESIGN 3.4): the
    // fracture volume depends on the pressure through the mechanics, and a one-pass
    // (explicit) coupling oscillates with growing amplitude once a crack opens (measured:
    // the injection pressure flipped sign every step). Each pass redoes the flow step from
    // the start-of-step state with the latest apertures; the pressure handed to the
    // mechanics is under-relaxed. Bonds break only after the pressure has settled, then the
    // step is iterated again with the new cracks.
    const std::vector<double> p_start = fs.pressure();
    const std::vector<double> cavity_start = fs.cavity();
    const Eigen::VectorXd u_start = u;
    std::vector<BondState> state_start = m.state;
    const std::vector<double> break_time_start = m.break_time;
    const std::vector<std::int8_t> break_mode_start = m.break_mode;
    const std::size_t events_start = r.events.size();
    const bool contacts_start = m.contacts_enabled;
    const std::size_t tethers_start = m.tethers.size();
    const std::vector<char> loose_tethered_start = loose_tethered;
    // With flow.voids_stay_open, voids that opened in an iteration of this step stay open
    // for the rest of it: a void's pair opening and closing from one coupling iteration to
    // the next switched a whole branch of voids on and off, and the iteration cycled between
    // the two states instead of converging (traced: rounds of the six-cluster scene at 2 576
    // discs stalled with 58 <-> 63 and 60 <-> 65 wet throats). Off by default: fluid then
    // also reaches cracks that broken bonds do not join to their perforation.
    std::vector<char> keep_voids(scene.flow_voids_stay_open ? lat->throats() : 0, 0);
    bool rejected = false, burst_step = false;
    int burst_wall_bond = -1;  // a bond at a wall no well touches, broken in a kept burst
    std::string reject_reason;
    std::vector<double> p_mech = p_mech_carry.empty() ? p_start : p_mech_carry;
    StepStats ss;
    BreakStats bs;
    int passes = 0, unconverged = 0;
    // One flow solve of the step from its start (pressures, bond states and fracture
    // volumes as the step began, so a bond broken in this step brings its whole opening as
    // new volume to fill) to the apertures of the current displacements.
    long wet_throats = 0;  // of the last flow pass (for the debug log)
    auto flow_pass = [&](std::vector<char>* keep) {
      auto sc = timer.scope("flow");
      std::swap(m.state, state_start);
      apertures(u_start);
      fs.set_pressure(p_start, cavity_start);
      for (WellRt& wr : wells)
        for (ClusterRt& c : wr.clusters) c.vfrac_ref = cluster_fracture_volume(c);
      std::swap(m.state, state_start);
      const std::vector<char> wet_now = apertures(u, keep);
      wet_throats = std::count(wet_now.begin(), wet_now.end(), 1);
      ss = fs.step(dt);
      r.flow_factorizations += ss.refactored;
      r.flow_rank1_columns += ss.rank1_updates;
      r.flow_refinements += ss.refinements;
      r.flow_stale_fallbacks += ss.stale_fallback;
      r.flow_extra_refinements += ss.extra_refinement;
      r.flow_update_fallbacks += ss.update_fallbacks;
      r.cavitation_solves += ss.cavitation_solves;
      r.cavitation_unsettled += !ss.cavitation_settled;
      for (WellRt& wr : wells)
        for (ClusterRt& c : wr.clusters) c.taken = cluster_inflow(wr, c, p_start, cavity_start, dt);
    };
    for (int round = 0;; ++round) {
      double change = 0;
      bool stalled = false;
      std::vector<double> history;  // the pressure change of each iteration of this round
      // The iterate whose flow answer came closest to it: where an unconverged round ends.
      double best_change = std::numeric_limits<double>::infinity();
      std::vector<double> p_best;
      Eigen::VectorXd u_best;
      // Each round (after breaks) is a new fixed point: the history of the last one misleads
      // (measured, benchmarks section 4: keeping it left 9 steps unconverged where none
      // were, and a run lost its equilibrium when kept across steps).
      accel.reset();
      // flow.coupling.fixed_stress: the wet crack pores' compliance dV_k/dp, measured from
      // the equilibrium under p_mech and under p_mech plus a small uniform rise on the wet
      // pores (a column sum of the crack's compliance matrix: exact for a uniform pressure
      // change, above the true answer for the others, so the stabilised map contracts).
      std::vector<double> compliance;
      if (scene.coupling_fixed_stress) {
        auto sc = timer.scope("mechanics");
        std::vector<char>* keep = keep_voids.empty() ? nullptr : &keep_voids;
        apply_fluid_forces(p_mech);
        const Eigen::VectorXd u_round = u;
        const SolveStats s0 = solver.solve(m, u);
        if (!s0.converged) {
          u = u_round;  // the round starts from where it stood, without a compliance
        } else {
          // Each open throat's fracture volume (half to each of its pores, as
          // FlowLattice::fracture_volume counts it) at the two states. Only throats open in
          // both count: a void or throat that opens between them brings its residual
          // aperture and its pair's whole gap at once, a jump that no pressure change of the
          // iteration's size answers linearly (measured on kgd_small.yaml's first step: such
          // jumps made up 99% of the difference at a 1 kPa rise, and a compliance 75x the
          // crack's stalled the round).
          const std::vector<char> wet0 = apertures(u, keep);
          const double h = lat->params().thickness, res = lat->params().residual_aperture;
          auto throat_volume = [&](int th) {
            return lat->is_open(th) ? (lat->aperture(th) + res) * lat->fracture_length(th) * h
                                    : -1.0;
          };
          std::vector<double> vol0(lat->throats());
          std::vector<char> wet_pore(lat->pores(), 0);
          for (int th = 0; th < lat->throats(); ++th) {
            vol0[th] = throat_volume(th);
            if (wet0[th]) wet_pore[lat->throat(th).a] = wet_pore[lat->throat(th).b] = 1;
          }
          // No wet crack (before the first break of a dry scene, or a stage not yet
          // pumped): nothing to stabilise, and the second solve is skipped.
          const bool any_wet = std::find(wet_pore.begin(), wet_pore.end(), 1) != wet_pore.end();
          double pscale = 0;
          for (double v : p_mech) pscale = std::max(pscale, std::abs(v));
          const double eps = std::max(1e3, 1e-3 * pscale);
          std::vector<double> pr = p_mech;
          for (int k = 0; k < lat->pores(); ++k)
            if (wet_pore[k]) pr[k] += eps;
          Eigen::VectorXd u1;
          bool s1_converged = false;
          if (any_wet) {
            apply_fluid_forces(pr);
            u1 = u;
            s1_converged = solver.solve(m, u1).converged;
          }
          if (s1_converged) {
            apertures(u1, keep);
            compliance.assign(lat->pores(), 0.0);
            for (int th = 0; th < lat->throats(); ++th) {
              const double v1 = throat_volume(th);
              if (vol0[th] < 0 || v1 < 0) continue;
              for (int k : {lat->throat(th).a, lat->throat(th).b})
                if (wet_pore[k]) compliance[k] += 0.5 * (v1 - vol0[th]) / eps;
            }
            for (double& c : compliance) c = std::max(0.0, c);
          }
        }
        apply_fluid_forces(p_mech);
        if (spdlog::should_log(spdlog::level::debug)) {
          double csum = 0;
          for (double v : compliance) csum += v;
          spdlog::debug("t = {:.6g} s, round {}: fixed-stress crack compliance {:.4g} m3/MPa{}",
                        t + dt, round, csum * 1e6,
                        compliance.empty()
                            ? " (not measured: no wet crack, or a mechanics solve did not converge)"
                            : "");
        }
      }
      for (int it = 0; it < scene.coupling_max_iterations; ++it) {
        if (stop_requested()) {
          reject_reason = "interrupted";
          break;
        }
        ++passes;
        if (!compliance.empty()) fs.set_stabilization(compliance, p_mech);
        flow_pass(keep_voids.empty() ? nullptr : &keep_voids);
        const std::vector<double>& p_new = fs.pressure();
        double num = 0, den = 0;
        for (std::size_t k = 0; k < p_new.size(); ++k) {
          num += (p_new[k] - p_mech[k]) * (p_new[k] - p_mech[k]);
          den += p_new[k] * p_new[k];
        }
        change = den > 0 ? std::sqrt(num / den) : std::sqrt(num);
        if (spdlog::should_log(spdlog::level::debug)) {
          const auto top = std::max_element(p_new.begin(), p_new.end());
          const Pore& at = lat->pore(static_cast<int>(top - p_new.begin()));
          spdlog::debug(
              "t = {:.6g} s (dt {:.3g} s), round {}, iteration {}: pressure change {:.3g}, {} wet "
              "throats, fracture volume {:.6g} m3, highest pore pressure {:.4g} MPa (pore at "
              "({:.4g}, {:.4g}) m), {} quasi-Newton columns",
              t + dt, dt, round, it, change, wet_throats, lat->total_fracture_volume(), *top / 1e6,
              at.cx, at.cy, accel.columns());
        }
        if (change < best_change) {  // (p_mech, u) are an equilibrium pair here
          best_change = change;
          p_best = p_mech;
          u_best = u;
        }
        // Fixed point p_mech = F(p_mech): the next pressure for the mechanics from the
        // flow's answer and the step's history (flow.coupling.acceleration).
        accel.next(p_mech, p_new);
        auto sc = timer.scope("mechanics");
        apply_fluid_forces(p_mech);
        const SolveStats st = solver.solve(m, u);
        if (check_displacements(t + dt, dt, min_dt, "coupling")) {
          reject_reason = displacement_reason;
          break;
        }
        if (!st.converged) {
          if (dt <= min_dt)
            throw common::RunError(fmt::format(
                "t = {:.6g} s: mechanics did not converge (relative residual {:.3g}) even at "
                "the smallest time step {:.3g} s",
                t + dt, st.residual, dt));
          reject_reason =
              fmt::format("mechanics did not converge (relative residual {:.3g})", st.residual);
          break;
        }
        history.push_back(change);
        if (change < scene.coupling_tolerance) break;
        // Stalled (coupling_stalled: from iteration 15 on, the last 8 iterations have not
        // halved the smallest change before them): the round stops as at the cap. Such a
        // round (a burst of breaks whose fixed point the iteration does not find) otherwise
        // ran to the cap. Counted on the iteration trace of the six-cluster scene at 21 027
        // discs: the rule saves 618 of its 4 891 passes and stops none of the 410 rounds
        // that converged (those that converged late, at 21-29 iterations, still improved).
        if (coupling_stalled(history)) {
          stalled = true;
          break;
        }
      }
      fs.clear_stabilization();
      if (!reject_reason.empty()) {
        rejected = true;
        break;
      }
      if (change >= scene.coupling_tolerance) {
        ++unconverged;
        // An unconverged round ends at its best iterate, not its last: the closing flow solve
        // then answers the displacements whose volume the fluid came closest to filling
        // (measured, kgd.yaml seed 4 at t = 363 s: from the last iterate, the accepted
        // pressure went to -10 MPa and the block broke up, 1 266 breaks and 600 pieces loose
        // by t = 368.6 s).
        if (best_change < change) {
          p_mech = p_best;
          u = u_best;
          // And the load that iterate balanced: the breaking below starts with an
          // equilibrium solve under m.f_ext, which still held the last iterate's fluid
          // forces, so the accepted displacements balanced another pressure than the one
          // carried into the next step (p_mech_carry), whose first solve then moved the rock
          // (measured: two_laterals_offset_100ft at 2 576 discs, the step after t = 52.98 s
          // squeezed a pore to 1.6e4 MPa and threw a disc 49 m at every cut down to 5e-7 s).
          apply_fluid_forces(p_mech);
        }
        const auto best = std::min_element(history.begin(), history.end());
        spdlog::warn(
            "t = {:.4g} s: flow-mechanics coupling left a pressure change of {:.2g} after {} "
            "iterations ({}; ended at its best iterate, {:.2g} at iteration {})",
            t + dt, change, history.size(),
            stalled ? "stalled: no halving over the last 8" : "flow.coupling.max_iterations",
            history.empty() ? change : *best, best - history.begin() + 1);
      }
      {
        auto sc = timer.scope("breaking");
        BreakOptions bo = scene.breaking;
        bo.max_breaks = std::min<long>(bo.max_breaks, scene.max_breaks_per_time_step + 1);
        // A step kept as an unstable burst breaks on round by round; its cascade is spread
        // over many tips, so separated bonds may break in one solve (mechanics.
        // burst_bonds_per_solve, BreakOptions::batch_separation).
        if (burst_step)
          bo.bonds_per_solve = std::max(bo.bonds_per_solve, scene.burst_bonds_per_solve);
        bo.after_breaks = [&] { apply_fluid_forces(p_mech); };  // a piece may be loose now
        bo.should_stop = [] { return stop_requested() != 0; };
        bs = equilibrate_and_break(m, solver, u, t + dt, bo, r.events);
        if (bs.stopped) {
          rejected = true;
          reject_reason = "interrupted";
          break;
        }
        if (check_displacements(t + dt, dt, min_dt, "breaking")) {
          rejected = true;
          reject_reason = displacement_reason;
          break;
        }
      }
      if (static_cast<long>(r.events.size() - events_start) > scene.max_breaks_per_time_step &&
          !burst_step) {
        // Too much failure in one step: redo it shorter, so the fluid follows the crack.
        // Unless the failure does not shrink with the step: an unstable burst, a cascade
        // of breaks at the pressure the step starts with. Cut to the smallest step, such a
        // burst crawled on at a few breaks per 1e-6 s step (measured: the 41 213-disc
        // six-cluster scene at t = 83.95 s, 12 cuts in 20 minutes). After three cuts at
        // the same time (the step 64x shorter), or with the step below 1e-2 of
        // time.step, the step is kept and breaks on round by round, the flow re-solved
        // between rounds (at most max_breaks_per_step bonds each).
        const bool burst =
            (burst_time == t && burst_cuts >= 3) || dt <= 1e-2 * scene.time_step || dt <= min_dt;
        if (burst) {
          burst_step = true;
          ++r.unstable_bursts;
          spdlog::info(
              "t = {:.4g} s: more than {} bonds broke in a step of {:.3g} s after {} cuts: an "
              "unstable burst, kept",
              t + dt, scene.max_breaks_per_time_step, dt, burst_time == t ? burst_cuts : 0);
        } else {
          burst_cuts = burst_time == t ? burst_cuts + 1 : 1;
          burst_time = t;
          rejected = true;
          reject_reason =
              fmt::format("more than {} bonds broke in one step", scene.max_breaks_per_time_step);
          break;
        }
      }
      if (!bs.last.converged) {
        if (dt <= min_dt)
          throw common::RunError(fmt::format(
              "t = {:.6g} s: mechanics did not converge (relative residual {:.3g}) even at the "
              "smallest time step {:.3g} s",
              t + dt, bs.last.residual, dt));
        rejected = true;  // e.g. cycling contacts: a shorter step changes less at once
        reject_reason =
            fmt::format("mechanics did not converge (relative residual {:.3g})", bs.last.residual);
        break;
      }
      r.final_residual = bs.last.residual;
      if (burst_step) {
        // Where the round broke: the extent of its breaks and how many in shear.
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        long shear = 0;
        for (std::size_t e = r.events.size() - bs.breaks; e < r.events.size(); ++e) {
          const Event& ev = r.events[e];
          x0 = std::min(x0, ev.x), x1 = std::max(x1, ev.x);
          y0 = std::min(y0, ev.y), y1 = std::max(y1, ev.y);
          shear += ev.mode == 1;
          const Bond& bd = pk.bonds[ev.bond];
          if (burst_wall_bond < 0 && (at_far_wall[bd.i] || at_far_wall[bd.j]))
            burst_wall_bond = ev.bond;
        }
        if (bs.breaks > 0)
          spdlog::info(
              "t = {:.4g} s: unstable burst, round {}: {} break(s) ({} shear) in x "
              "{:.4g}..{:.4g}, y {:.4g}..{:.4g} m; {} in the step, {} coupling passes",
              t + dt, round, bs.breaks, shear, x0, x1, y0, y1, r.events.size() - events_start,
              passes);
        // An unstable burst that breaks bonds at a wall ends the step, and with
        // time.stop_at_boundary the run (below), whether or not the fluid has followed it
        // there: the walls hold the far field by imposed displacements, and the rounds that
        // followed crushed the rock against them (measured: the six-cluster scene at 800 cP,
        // full resolution: at t = 80.71 s rounds of 51 breaks in x 56.1-60.7 m, y 25-31 m,
        // between the last cluster's fracture and the right wall at 61 m; without this rule
        // the pieces broken loose grew from 36 to 363 in about 20 minutes and the run did not
        // get past t = 80.72 s). Not a wall that a well touches: that is the wells' symmetry
        // plane, where fractures start (from result.h5: 22 bursts of 13 test-resolution
        // chapter 3 runs, seeds 11-15, broke bonds at the bottom wall, none at another).
        if (scene.stop_at_boundary && burst_wall_bond >= 0) break;
      }
      if (bs.breaks == 0 || round >= 20) break;
    }
    if (!rejected) {
      // The closing flow solve: the mechanics solve after the last flow solve, and any
      // breaks of the last round, moved the discs, so the fracture volume of the accepted
      // displacements was not the one that solve balanced (measured on kgd.yaml, seed 3,
      // before: 1e-5 to 2e-4 of the step's injected volume in converged steps, 4.2% in an
      // unconverged one, 1.3e-4 of all that was pumped over the run, none of it seen by the
      // flow solve's own balance). Solved again with the apertures of the accepted state, as
      // the end of the step computes them, the step conserves the fluid of that state; its
      // pressure then differs from the one the mechanics saw by the coupling's change.
      flow_pass(nullptr);
    }
    if (rejected) {
      m.state = state_start;
      m.break_time = break_time_start;
      m.break_mode = break_mode_start;
      m.contacts_enabled = contacts_start;
      m.tethers.resize(tethers_start);
      loose_tethered = loose_tethered_start;
      r.events.resize(events_start);
      u = u_start;
      apertures(u_start);
      fs.set_pressure(p_start, cavity_start);
      m.f_ext = f_mech;
      if (const int sig = stop_requested()) {
        interrupted(sig);
        break;
      }
      if (container_particle >= 0) {
        r.stop_reason = fmt::format(
            "a fracture reached the container at ({:.4g}, {:.4g}) m in the step from t = {:.6g} "
            "s (it threw the particle there out; the step was rolled back)",
            pk.x[container_particle], pk.y[container_particle], t);
        spdlog::info("{}: run ended (time.stop_at_boundary)", r.stop_reason);
        break;
      }
      dt = std::max(min_dt, dt / 4);
      ++r.time_step_cuts;
      spdlog::info("t = {:.4g} s: {}; step rejected, retried with dt = {:.3g} s", t, reject_reason,
                   dt);
      continue;
    }
    if (unconverged > 0)
      p_mech_carry = p_mech;
    else
      p_mech_carry.clear();
    const double vf_solved = lat->total_fracture_volume();
    wet = apertures(u);
    // The balance of the accepted state: the fracture volume its displacements hold, which
    // the closing solve balanced (a difference here is fluid made or lost between steps).
    MassBalance state_balance = ss.balance;
    state_balance.fracture += lat->total_fracture_volume() - vf_solved;
    const double err = state_balance.relative_error();
    r.max_mass_balance_error = std::max(r.max_mass_balance_error, err);
    if (!std::isfinite(err) || err > 1e-8)
      throw common::RunError(fmt::format(
          "t = {:.6g} s: fluid mass balance broken (relative error {:.3g} > 1e-8; injected "
          "{:.6g}, stored {:.6g}, fracture {:.6g}, cavity {:.6g}, leaked {:.6g} m3)",
          t + dt, err, ss.balance.injected, ss.balance.stored, ss.balance.fracture,
          ss.balance.cavity, ss.balance.leaked));
    injected_total += ss.balance.injected;
    stored_total += ss.balance.stored;
    fracture_total += ss.balance.fracture;
    leaked_total += ss.balance.leaked;
    cavity_total += ss.balance.cavity;
    r.cavitated_pores_max = std::max(r.cavitated_pores_max, ss.cavitated_pores);
    r.coupling_passes += passes;
    r.coupling_unconverged += unconverged;
    for (double pk : fs.pressure())
      if (!std::isfinite(pk))
        throw common::RunError(fmt::format("t = {:.6g} s: pore pressure is not finite", t + dt));
    t += dt;
    ++step;
    for (std::size_t k = 0; k < scene.injections.size(); ++k) {
      WellboreSeries& w = r.wellbores[k];
      w.time.push_back(t);
      w.pressure.push_back(fs.pressure()[source_pores[k]]);
      w.unconverged_rounds.push_back(static_cast<std::int32_t>(unconverged));
      w.rate.push_back(scene.injections[k].rate);
      w.injected += scene.injections[k].rate * dt;
    }
    for (WellRt& wr : wells) {
      WellboreSeries& w = r.wellbores[wr.series];
      const double rate = wr.stage >= 0 ? wr.w->stages[wr.stage].rate : 0.0;
      w.time.push_back(t);
      w.pressure.push_back(well_pressure(wr));
      w.unconverged_rounds.push_back(static_cast<std::int32_t>(unconverged));
      w.rate.push_back(rate);
      w.injected += rate * dt;
      for (std::size_t c = 0; c < wr.clusters.size(); ++c) {
        const ClusterRt& cl = wr.clusters[c];
        w.cluster_rate[c].push_back(cl.stage == wr.stage ? cl.taken : 0.0);
        w.cluster_pressure[c].push_back(fs.pressure()[cl.pores.front()]);
      }
    }
    if (scene.snapshot_every > 0 && step % scene.snapshot_every == 0) {
      r.snapshots.push_back(take_snapshot(m, u, t));
      r.snapshots.back().pore_pressure = fs.pressure();
    }
    // Adaptive step (DESIGN 3.4): shorter when many bonds broke, longer when none did.
    if (r.events.size() == events_start) {
      dt = std::min(scene.max_time_step, dt * scene.time_growth);
    }
    progress.update(step,
                    fmt::format("t = {:.4g} s, p = {:.4g} MPa, {} bonds broken", t,
                                r.wellbores.empty() ? 0.0 : r.wellbores[0].pressure.back() / 1e6,
                                r.events.size()));
    // A wet fracture at the container: the walls hold the far-field stress by imposed
    // displacements, so a particle there cut loose from the rock is pushed into the
    // fracture with nothing to hold it (measured on the 21 000-disc six-cluster scene: a
    // wall disc moved 191 m). The dissertation's runs end there too.
    if (scene.stop_at_boundary && r.events.size() > events_start) {
      for (int th = 0; th < lat->throats() && r.stop_reason.empty(); ++th) {
        if (!wet[th] || throat_bond[th] < 0 || m.state[throat_bond[th]] != BondState::kBroken)
          continue;
        const Bond& bd = m.packing().bonds[throat_bond[th]];
        for (int i : {bd.i, bd.j})
          if (at_container[i]) {
            r.stop_reason = fmt::format(
                "a fracture reached the container at ({:.4g}, {:.4g}) m at t = {:.6g} s",
                m.packing().x[i], m.packing().y[i], t);
            break;
          }
      }
      if (r.stop_reason.empty() && burst_wall_bond >= 0) {
        const Bond& bd = pk.bonds[burst_wall_bond];
        r.stop_reason = fmt::format(
            "an unstable burst broke bonds at the container (bond {} at ({:.4g}, {:.4g}) m) in "
            "the step to t = {:.6g} s",
            burst_wall_bond, 0.5 * (pk.x[bd.i] + pk.x[bd.j]), 0.5 * (pk.y[bd.i] + pk.y[bd.j]), t);
      }
      if (!r.stop_reason.empty()) {
        spdlog::info("{}: run ended (time.stop_at_boundary)", r.stop_reason);
        break;
      }
    }
  }
  progress.finish();
  r.flow_steps = step;
  r.relaxation_fallbacks = solver.fallbacks;
  r.coupling_fallbacks = accel.fallbacks();
  r.coupling_restarts = accel.restarts();
  r.mechanics_solves = solver.solves;
  r.mechanics_passes = solver.passes;
  r.end_time = t;
  {
    MassBalance total;
    total.injected = injected_total;
    total.stored = stored_total;
    total.fracture = fracture_total;
    total.leaked = leaked_total;
    total.cavity = cavity_total;
    r.cumulative_mass_balance_error = total.relative_error();
  }
  if (r.cavitated_pores_max > 0) r.effects.push_back("cavitation");  // it acted
  if (loose_grain_flow) r.effects.push_back("loose_grain_flow");     // it acted
  r.pore_x.resize(lat->pores());
  r.pore_y.resize(lat->pores());
  for (int k = 0; k < lat->pores(); ++k) {
    r.pore_x[k] = lat->pore(k).cx;
    r.pore_y[k] = lat->pore(k).cy;
  }
  r.pore_pressure = fs.pressure();
  if (scene.cavitation) r.pore_cavity = fs.cavity();
  // The voids (bondless pairs) open and wet at the end: they join a perforation to cracks
  // its fluid reached through them (fracture_summary follows them).
  r.wet_voids.clear();
  for (int th = 0; th < lat->throats(); ++th)
    if (wet[th] && throat_bond[th] < 0)
      r.wet_voids.push_back({lat->throat(th).i, lat->throat(th).j});
}

}  // namespace fracsim::detail
