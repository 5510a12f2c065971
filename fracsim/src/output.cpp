// result.h5 and its XDMF index (INTERFACES.md; DESIGN 3.8). All SI.
#include <cmath>
#include <fstream>

#include <fmt/format.h>

#include "common/fs.hpp"
#include "common/h5.hpp"
#include "common/version.hpp"
#include "fracsim/run.hpp"

namespace fracsim {
namespace {

std::string xdmf_index(const RunResult& r, const std::string& h5, std::size_t nfrac) {
  const std::size_t n = r.packing.size();
  std::string s;
  s += "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n";
  s += "<Xdmf Version=\"2.0\">\n <Domain>\n";
  auto item = [&](const std::string& path, std::size_t rows, int cols, const char* type, int prec) {
    const std::string dims = cols > 1 ? fmt::format("{} {}", rows, cols) : fmt::format("{}", rows);
    return fmt::format(
        "<DataItem Dimensions=\"{}\" NumberType=\"{}\" Precision=\"{}\" Format=\"HDF\">{}:{}"
        "</DataItem>",
        dims, type, prec, h5, path);
  };
  auto particles_grid = [&](const std::string& name, const std::string& group, double time) {
    std::string g = fmt::format("  <Grid Name=\"{}\" GridType=\"Uniform\">\n", name);
    if (time >= 0) g += fmt::format("   <Time Value=\"{:.17g}\"/>\n", time);
    g += fmt::format("   <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{}\"/>\n", n);
    g += "   <Geometry GeometryType=\"XY\">" + item("/particles/xy", n, 2, "Float", 8) +
         "</Geometry>\n";
    g += "   <Attribute Name=\"radius\" Center=\"Node\">" + item("/particles/r", n, 1, "Float", 8) +
         "</Attribute>\n";
    for (const char* f : {"ux", "uy", "theta"})
      g += fmt::format("   <Attribute Name=\"{}\" Center=\"Node\">", f) +
           item(group + "/" + f, n, 1, "Float", 8) + "</Attribute>\n";
    if (time < 0 && r.mean_stress.size() == n)
      g += "   <Attribute Name=\"mean_stress\" Center=\"Node\">" +
           item("/particles/mean_stress", n, 1, "Float", 8) + "</Attribute>\n";
    g += "  </Grid>\n";
    return g;
  };
  s += particles_grid("particles", "/particles", -1);
  if (nfrac > 0) {
    s += "  <Grid Name=\"fractures\" GridType=\"Uniform\">\n";
    s += fmt::format(
        "   <Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" NumberOfElements=\"{}\">",
        nfrac);
    s += item("/fractures/connectivity", nfrac, 2, "Int", 4) + "</Topology>\n";
    s += "   <Geometry GeometryType=\"XY\">" + item("/fractures/nodes", 2 * nfrac, 2, "Float", 8) +
         "</Geometry>\n";
    s += "   <Attribute Name=\"aperture\" Center=\"Cell\">" +
         item("/fractures/aperture", nfrac, 1, "Float", 8) + "</Attribute>\n";
    s += "   <Attribute Name=\"kind\" Center=\"Cell\">" +
         item("/fractures/kind", nfrac, 1, "Int", 4) + "</Attribute>\n";
    s += "  </Grid>\n";
  }
  if (!r.snapshots.empty()) {
    s += "  <Grid Name=\"snapshots\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t k = 0; k < r.snapshots.size(); ++k)
      s += particles_grid(fmt::format("step{}", k), fmt::format("/snapshots/{}", k),
                          r.snapshots[k].time);
    s += "  </Grid>\n";
  }
  s += " </Domain>\n</Xdmf>\n";
  return s;
}

}  // namespace

void write_outputs(const Scene& scene, const RunResult& r, const std::string& h5_path,
                   const std::string& xdmf_path, const std::string& h5_name_in_xdmf) {
  const Packing& p = r.packing;
  const std::size_t n = p.size(), nb = p.bonds.size();
  common::H5Writer h(h5_path);
  h.attribute("/", "units", "SI");
  h.attribute("/", "scene", scene.text);
  h.attribute("/", "scene_file", scene.file);
  h.attribute("/", "effective_configuration", scene.effective);
  h.attribute("/", "version", common::version());
  h.attribute("/", "seed", static_cast<std::int64_t>(scene.seed));
  h.attribute("/", "view", scene.view);
  h.attribute("/", "thickness_m", scene.thickness);

  std::vector<double> xy(2 * n), ux(n), uy(n), th(n);
  for (std::size_t i = 0; i < n; ++i) {
    xy[2 * i] = p.x[i];
    xy[2 * i + 1] = p.y[i];
    ux[i] = r.u[3 * i];
    uy[i] = r.u[3 * i + 1];
    th[i] = r.u[3 * i + 2];
  }
  h.write("/particles/x", p.x);
  h.write("/particles/y", p.y);
  h.write("/particles/r", p.r);
  h.write("/particles/xy", xy, 2);
  h.write("/particles/ux", ux);
  h.write("/particles/uy", uy);
  h.write("/particles/theta", th);
  if (r.mean_stress.size() == n) {
    h.write("/particles/mean_stress", r.mean_stress);
    h.attribute("/particles/mean_stress", "meaning",
                "0.5 tr(sigma) per particle from its bond and contact forces at the end, Pa, "
                "tension positive");
  }

  std::vector<std::int32_t> bi(nb), bj(nb), state(nb), mode(nb);
  std::vector<double> btime(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    bi[b] = p.bonds[b].i;
    bj[b] = p.bonds[b].j;
    state[b] = static_cast<std::int32_t>(r.bond_state[b]);
    mode[b] = r.break_mode[b];
    btime[b] = r.break_time[b];
  }
  h.write("/bonds/i", bi);
  h.write("/bonds/j", bj);
  h.write("/bonds/state", state);
  h.write("/bonds/break_time", btime);
  h.write("/bonds/break_mode", mode);
  h.attribute("/bonds", "state_codes", "0 intact, 1 broken, 2 pre-existing (natural/open)");
  h.attribute("/bonds", "break_mode_codes", "-1 intact, 0 tensile, 1 shear, 2 pre-existing");

  // Fracture segments: one per open (non-intact) bond, on the face between the two discs
  // (through the contact point, normal to the bond, length (r_i + r_j)/sqrt(3) = the face
  // of a hexagonal packing), with the opening as aperture.
  std::vector<double> x0, y0, x1, y1, ap, nodes;
  std::vector<std::int32_t> kind, conn;
  for (std::size_t b = 0; b < nb; ++b) {
    if (r.bond_state[b] == BondState::kIntact) continue;
    const Bond& bd = p.bonds[b];
    const double dx = p.x[bd.j] - p.x[bd.i], dy = p.y[bd.j] - p.y[bd.i];
    const double len = std::hypot(dx, dy), nx = dx / len, ny = dy / len;
    const double wi = p.r[bd.i] / (p.r[bd.i] + p.r[bd.j]);
    const double cx = p.x[bd.i] + wi * dx, cy = p.y[bd.i] + wi * dy;
    const double half = 0.5 * (p.r[bd.i] + p.r[bd.j]) / std::sqrt(3.0);
    const double open =
        nx * (r.u[3 * bd.j] - r.u[3 * bd.i]) + ny * (r.u[3 * bd.j + 1] - r.u[3 * bd.i + 1]);
    const std::int32_t k = static_cast<std::int32_t>(x0.size());
    x0.push_back(cx + half * ny);
    y0.push_back(cy - half * nx);
    x1.push_back(cx - half * ny);
    y1.push_back(cy + half * nx);
    ap.push_back(std::max(0.0, open));
    kind.push_back(r.bond_state[b] == BondState::kNatural ? 1 : 0);
    nodes.insert(nodes.end(), {x0.back(), y0.back(), x1.back(), y1.back()});
    conn.insert(conn.end(), {2 * k, 2 * k + 1});
  }
  h.write("/fractures/x0", x0);
  h.write("/fractures/y0", y0);
  h.write("/fractures/x1", x1);
  h.write("/fractures/y1", y1);
  h.write("/fractures/aperture", ap);
  h.write("/fractures/kind", kind);
  h.write("/fractures/nodes", nodes, 2);
  h.write("/fractures/connectivity", conn, 2);
  h.attribute("/fractures", "kind_codes", "0 hydraulic/mechanical, 1 natural/pre-existing");

  std::vector<double> et, ex, ey, ee;
  std::vector<std::int32_t> em;
  for (const Event& e : r.events) {
    et.push_back(e.time);
    ex.push_back(e.x);
    ey.push_back(e.y);
    ee.push_back(e.energy);
    em.push_back(e.mode);
  }
  h.write("/events/time", et);
  h.write("/events/x", ex);
  h.write("/events/y", ey);
  h.write("/events/mode", em);
  h.write("/events/energy", ee);
  h.attribute("/events", "time_meaning",
              scene.has_flow() ? "seconds since pumping started"
                               : "load fraction of the quasi-static ramp (dry scene)");

  for (std::size_t k = 0; k < r.snapshots.size(); ++k) {
    const Snapshot& s = r.snapshots[k];
    const std::string g = fmt::format("/snapshots/{}", k);
    h.write(g + "/ux", s.ux);
    h.write(g + "/uy", s.uy);
    h.write(g + "/theta", s.theta);
    h.write(g + "/bond_state", s.bond_state);
    if (!s.pore_pressure.empty()) h.write(g + "/pore_pressure", s.pore_pressure);  // at /flow/x, y
    h.attribute(g, "time", s.time);
  }
  if (!r.pore_pressure.empty()) {
    h.write("/flow/x", r.pore_x);
    h.write("/flow/y", r.pore_y);
    h.write("/flow/pressure", r.pore_pressure);
    if (!r.pore_cavity.empty()) h.write("/flow/cavity", r.pore_cavity);  // fluid.cavitation
    h.attribute("/flow", "meaning", "pore (Delaunay triangle) centroids and final pressures");
  }
  for (const WellboreSeries& w : r.wellbores) {
    const std::string g = "/wellbore/" + w.name;
    h.write(g + "/time", w.time);
    h.write(g + "/pressure", w.pressure);
    h.write(g + "/rate", w.rate);
    h.write(g + "/unconverged_rounds", w.unconverged_rounds);
    h.attribute(g, "x", w.x);
    h.attribute(g, "y", w.y);
    h.attribute(g, "injected_volume_m3", w.injected);
    for (std::size_t c = 0; c < w.cluster_names.size(); ++c) {
      const std::string cg = g + "/clusters/" + w.cluster_names[c].substr(w.name.size() + 1);
      h.write(cg + "/rate", w.cluster_rate[c]);
      h.write(cg + "/pressure", w.cluster_pressure[c]);
    }
  }
  for (std::size_t c = 0; c < r.cracks.size(); ++c) {
    const CrackResult& cr = r.cracks[c];
    std::vector<double> sv, w;
    for (std::size_t k = 0; k < cr.cuts.size(); ++k) {
      sv.push_back(cr.cuts[k].s);
      w.push_back(cr.opening[k]);
    }
    const std::string g = fmt::format("/cracks/{}", c);
    h.write(g + "/s", sv);
    h.write(g + "/opening", w);
    h.attribute(g, "half_length", cr.crack.half_length);
    h.attribute(g, "pressure", cr.crack.pressure);
  }
  h.close();
  common::write_file_atomic(xdmf_path, xdmf_index(r, h5_name_in_xdmf, x0.size()));
}

}  // namespace fracsim
