#include "mapper/deck.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <fmt/format.h>

namespace mapper {

namespace {
constexpr double kFt = 0.3048;
constexpr double kPsi = 6894.757293168;
constexpr double kMilliDarcy = 9.869233e-16;

// Values in Eclipse cell order (I fastest, J, then K = 1 at the top), run-length coded
// ("3*0.1"), at most a few per line.
std::string keyword_array(const std::string& kw, const flow::Grid& g, const std::vector<double>& v,
                          double scale, const char* fmtspec) {
  std::vector<std::string> items;
  for (int K = 0; K < g.nz; ++K) {
    const int k = g.nz - 1 - K;
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i)
        items.push_back(fmt::format(fmtspec, v[g.index(i, j, k)] * scale));
  }
  std::string out = kw + "\n";
  int on_line = 0;
  for (std::size_t a = 0; a < items.size();) {
    std::size_t b = a;
    while (b < items.size() && items[b] == items[a]) ++b;
    out += (b - a > 1 ? fmt::format("{}*{}", b - a, items[a]) : items[a]) + " ";
    if (++on_line == 8) {
      out += "\n";
      on_line = 0;
    }
    a = b;
  }
  return out + "/\n";
}
}  // namespace

std::string grid_xdmf(const flow::Grid& g, const std::string& h5) {
  const std::string dims = fmt::format("{} {} {}", g.nz, g.ny, g.nx);
  std::string s =
      "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      "<Xdmf Version=\"2.0\">\n <Domain>\n  <Grid Name=\"grid\" GridType=\"Uniform\">\n";
  s += fmt::format("   <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"{} {} {}\"/>\n",
                   g.nz + 1, g.ny + 1, g.nx + 1);
  s += "   <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n";
  s += fmt::format(
      "    <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
      "Format=\"XML\">{:.17g} {:.17g} {:.17g}</DataItem>\n",
      g.origin[2], g.origin[1], g.origin[0]);
  s += fmt::format(
      "    <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
      "Format=\"XML\">{:.17g} {:.17g} {:.17g}</DataItem>\n   </Geometry>\n",
      g.dz, g.dy, g.dx);
  const std::pair<const char*, const char*> fields[] = {{"kx", "Float\" Precision=\"8"},
                                                        {"ky", "Float\" Precision=\"8"},
                                                        {"kz", "Float\" Precision=\"8"},
                                                        {"porosity", "Float\" Precision=\"8"},
                                                        {"fracture", "Int\" Precision=\"4"}};
  for (const auto& [name, type] : fields)
    s += fmt::format(
        "   <Attribute Name=\"{0}\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
        "    <DataItem Dimensions=\"{1}\" NumberType=\"{2}\" Format=\"HDF\">{3}:/{0}</DataItem>\n"
        "   </Attribute>\n",
        name, dims, type, h5);
  s += "  </Grid>\n </Domain>\n</Xdmf>\n";
  return s;
}

double standing_rs(double p, double api, double gg, double t) {
  return gg * std::pow((p / 18.2 + 1.4) * std::pow(10.0, 0.0125 * api - 0.00091 * t), 1.2048);
}

double standing_bo(double rs, double api, double gg, double t) {
  const double go = 141.5 / (131.5 + api);
  return 0.9759 + 0.00012 * std::pow(rs * std::sqrt(gg / go) + 1.25 * t, 1.2);
}

double beggs_robinson_viscosity(double rs, double api, double t) {
  const double x = std::pow(t, -1.163) * std::exp(6.9824 - 0.04658 * api);
  const double dead = std::pow(10.0, x) - 1.0;
  const double A = 10.715 * std::pow(rs + 100.0, -0.515), B = 5.44 * std::pow(rs + 150.0, -0.338);
  return A * std::pow(dead, B);
}

std::string eclipse_deck(const flow::Grid& g, const BlackOil& b, const WellSpec& w,
                         const Schedule& s, const std::string& title) {
  const double api = b.api, gg = b.gas_gravity, T = b.temperature_degF;
  const double pb = b.bubble_point / kPsi, pi = b.initial_pressure / kPsi;
  std::ostringstream d;
  d << "-- Written by fracpipe mapper (FIELD units). Black oil from Standing (1947) and\n"
       "-- Beggs-Robinson (1975) correlations; parameters after the seed's Table 6.3.\n";
  d << "RUNSPEC\nTITLE\n" << title << "\n";
  d << fmt::format("DIMENS\n{} {} {} /\n", g.nx, g.ny, g.nz);
  d << "OIL\nWATER\nGAS\nDISGAS\nFIELD\nTABDIMS\n/\nEQLDIMS\n/\n";
  d << fmt::format("WELLDIMS\n1 {} 1 1 /\n", g.nz);
  d << "START\n1 'JAN' 2020 /\nUNIFOUT\n";
  d << "GRID\nINIT\n";
  d << fmt::format("DX\n{}*{:.10g} /\nDY\n{}*{:.10g} /\nDZ\n{}*{:.10g} /\n", g.cells(), g.dx / kFt,
                   g.cells(), g.dy / kFt, g.cells(), g.dz / kFt);
  d << fmt::format("TOPS\n{}*{:.10g} /\n", g.nx * g.ny, b.top / kFt);
  d << keyword_array("PERMX", g, g.kx, 1.0 / kMilliDarcy, "{:.6g}");
  d << keyword_array("PERMY", g, g.ky, 1.0 / kMilliDarcy, "{:.6g}");
  d << keyword_array("PERMZ", g, g.kz, 1.0 / kMilliDarcy, "{:.6g}");
  d << keyword_array("PORO", g, g.porosity, 1.0, "{:.6g}");

  d << "PROPS\n";
  d << fmt::format("PVTW\n{:.6g} 1.02 3.0E-6 0.3 0 /\n", pi);
  d << fmt::format("ROCK\n{:.6g} {:.6g} /\n", b.rock_reference_pressure / kPsi,
                   b.rock_compressibility * kPsi);
  const double go = 141.5 / (131.5 + api);
  d << fmt::format("DENSITY\n{:.6g} 62.4 {:.6g} /\n", 62.428 * go, 0.0764 * gg);
  // Corey relative permeabilities with connate water = initial water saturation.
  const double swc = b.water_saturation;
  d << "SWOF\n";
  for (int n = 0; n <= 10; ++n) {
    const double sw = swc + (1 - swc) * n / 10.0, se = (sw - swc) / (1 - swc);
    d << fmt::format("{:.6f} {:.6f} {:.6f} 0\n", sw, 0.3 * se * se * se, (1 - se) * (1 - se));
  }
  d << "/\nSGOF\n";
  const double sgmax = 1 - swc;
  for (int n = 0; n <= 10; ++n) {
    const double sg = sgmax * n / 10.0, se = sg / sgmax;
    d << fmt::format("{:.6f} {:.6f} {:.6f} 0\n", sg, 0.8 * se * se, (1 - se) * (1 - se));
  }
  d << "/\n";
  // Dry gas: Papay z-factor with Sutton pseudo-criticals, a Lee-type viscosity trend.
  const double tpc = 169.2 + 349.5 * gg - 74.0 * gg * gg, ppc = 756.8 - 131.0 * gg - 3.6 * gg * gg;
  const double tr = (T + 459.67) / tpc;
  d << "PVDG\n";
  double bg_prev = 1e30;
  const double pmax = std::max(2 * pi, pi + 3000);
  for (const double p :
       {14.7, 200.0, 500.0, 1000.0, 2000.0, 3000.0, 4000.0, 5000.0, 6500.0, pmax}) {
    const double pr = p / ppc;
    const double z = std::max(0.3, 1 - 3.52 * pr / std::pow(10.0, 0.9813 * tr) +
                                       0.274 * pr * pr / std::pow(10.0, 0.8157 * tr));
    // Papay's fit leaves its range at high reduced pressure; keep B_g decreasing as
    // Eclipse requires.
    bg_prev = std::min(5.04 * z * (T + 459.67) / p, 0.98 * bg_prev);  // rb/Mscf
    const double bg = bg_prev;
    d << fmt::format("{:.6g} {:.6g} {:.6g}\n", p, bg, 0.0125 + 2.5e-6 * p);
  }
  d << "/\nPVTO\n";
  // Saturated rows up to the bubble point, each with an undersaturated branch (oil
  // compressibility 1.5e-5 1/psi, viscosity rising 4e-5 per psi).
  const int rows = 8;
  for (int r = 0; r <= rows; ++r) {
    const double p = 14.7 + (pb - 14.7) * r / rows;
    const double rs = standing_rs(p, api, gg, T);
    const double bo = standing_bo(rs, api, gg, T), mu = beggs_robinson_viscosity(rs, api, T);
    const double pu = pmax;
    d << fmt::format("{:.6g} {:.6g} {:.6g} {:.6g}\n", rs / 1000.0, p, bo, mu);
    d << fmt::format("      {:.6g} {:.6g} {:.6g} /\n", pu, bo * std::exp(-1.5e-5 * (pu - p)),
                     mu * (1 + 4e-5 * (pu - p)));
  }
  d << "/\n";
  const double rsb = standing_rs(pb, api, gg, T) / 1000.0;
  const double top = b.top / kFt, bottom = top + g.nz * g.dz / kFt;
  d << "SOLUTION\nEQUIL\n";
  d << fmt::format("{:.6g} {:.6g} {:.6g} 0 {:.6g} 0 1 0 0 /\n", top, pi, bottom + 100, top - 100);
  d << fmt::format("RSVD\n{:.6g} {:.6g}\n{:.6g} {:.6g} /\n", top - 100, rsb, bottom + 100, rsb);
  d << "SUMMARY\nFOIP\nFOPR\nFOPT\nFPR\nFGOR\nWBHP\n/\nWOPR\n/\nWGOR\n/\nWOPT\n/\n";
  d << "SCHEDULE\nRPTRST\n'BASIC=1' /\n";
  const int iw = std::clamp(static_cast<int>(std::floor((w.x - g.origin[0]) / g.dx)), 0, g.nx - 1);
  const int jw = std::clamp(static_cast<int>(std::floor((w.y - g.origin[1]) / g.dy)), 0, g.ny - 1);
  d << fmt::format("WELSPECS\n'{}' 'G1' {} {} 1* 'OIL' /\n/\n", w.name, iw + 1, jw + 1);
  d << fmt::format("COMPDAT\n'{}' {} {} 1 {} 'OPEN' 1* 1* {:.6g} /\n/\n", w.name, iw + 1, jw + 1,
                   g.nz, 2 * w.radius / kFt);
  d << fmt::format("WCONPROD\n'{}' 'OPEN' 'BHP' 5* {:.6g} /\n/\n", w.name, w.bhp / kPsi);
  d << fmt::format("TSTEP\n{}*{:.10g} /\nEND\n", s.steps, s.step / 86400.0);
  return d.str();
}

}  // namespace mapper
