#include "common/units.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "common/config.hpp"  // suggest()

namespace common {
namespace {

struct UnitDef {
  const char* symbol;
  double si;
  Dim dim;
};

constexpr double kPi = 3.14159265358979323846;
constexpr double kPsi = 6894.757293168361;  // lbf/in^2 = 0.45359237 kg * g0 / (0.0254 m)^2
constexpr double kFt = 0.3048;
constexpr double kDarcy = 9.869233e-13;
constexpr Dim kMass{1, 0, 0, 0};

// Every unit symbol we accept, with its SI value. Prefixed forms are listed explicitly
// (no general SI prefix rule) so that "min", "mD" and "Pa" cannot be misread.
const std::vector<UnitDef>& units() {
  static const std::vector<UnitDef> table = {
      // pressure, stress, modulus
      {"Pa", 1.0, dim::kPressure},
      {"kPa", 1e3, dim::kPressure},
      {"MPa", 1e6, dim::kPressure},
      {"GPa", 1e9, dim::kPressure},
      {"psi", kPsi, dim::kPressure},
      {"ksi", 1e3 * kPsi, dim::kPressure},
      {"bar", 1e5, dim::kPressure},
      {"atm", 101325.0, dim::kPressure},
      // length
      {"m", 1.0, dim::kLength},
      {"cm", 1e-2, dim::kLength},
      {"mm", 1e-3, dim::kLength},
      {"um", 1e-6, dim::kLength},
      {"km", 1e3, dim::kLength},
      {"ft", kFt, dim::kLength},
      {"in", 0.0254, dim::kLength},
      // time
      {"s", 1.0, dim::kTime},
      {"ms", 1e-3, dim::kTime},
      {"min", 60.0, dim::kTime},
      {"h", 3600.0, dim::kTime},
      {"hr", 3600.0, dim::kTime},
      {"d", 86400.0, dim::kTime},
      {"day", 86400.0, dim::kTime},
      // permeability
      {"D", kDarcy, dim::kPermeability},
      {"mD", kDarcy * 1e-3, dim::kPermeability},
      {"uD", kDarcy * 1e-6, dim::kPermeability},
      {"nD", kDarcy * 1e-9, dim::kPermeability},
      // viscosity
      {"P", 0.1, dim::kViscosity},
      {"cP", 1e-3, dim::kViscosity},
      // volume
      {"bbl", 0.158987294928, dim::kVolume},  // 42 US gal
      {"gal", 3.785411784e-3, dim::kVolume},  // US gallon, 231 in^3
      {"L", 1e-3, dim::kVolume},
      // mass, force, energy
      {"kg", 1.0, kMass},
      {"g", 1e-3, kMass},
      {"N", 1.0, Dim{1, 1, -2, 0}},
      {"J", 1.0, Dim{1, 2, -2, 0}},
      // angle
      {"rad", 1.0, dim::kAngle},
      {"deg", kPi / 180.0, dim::kAngle},
      // dimensionless
      {"%", 1e-2, dim::kNone},
  };
  return table;
}

const UnitDef* find_unit(const std::string& symbol) {
  for (const auto& u : units())
    if (symbol == u.symbol) return &u;
  return nullptr;
}

std::vector<std::string> unit_symbols() {
  std::vector<std::string> out;
  for (const auto& u : units()) out.push_back(u.symbol);
  return out;
}

Dim add(Dim a, const Dim& b, int times) {
  a.mass += times * b.mass;
  a.length += times * b.length;
  a.time += times * b.time;
  a.angle += times * b.angle;
  return a;
}

struct DimName {
  Dim dim;
  const char* name;
  const char* example;
  const char* si_unit;
};

const std::vector<DimName>& dim_names() {
  static const std::vector<DimName> table = {
      {dim::kNone, "dimensionless number", "0.25", ""},
      {dim::kLength, "length", "10 m", "m"},
      {dim::kArea, "area/permeability", "100 mD", "m^2"},
      {dim::kVolume, "volume", "100 bbl", "m^3"},
      {dim::kTime, "time", "30 min", "s"},
      {dim::kPressure, "pressure", "48 MPa", "Pa"},
      {dim::kCompressibility, "compressibility", "1e-9 1/Pa", "1/Pa"},
      {dim::kViscosity, "viscosity", "1 cP", "Pa*s"},
      {dim::kRate, "volume rate", "80 bbl/min", "m^3/s"},
      {dim::kDiffusivity, "diffusivity", "1e-6 m^2/s", "m^2/s"},
      {dim::kDensity, "density", "1000 kg/m^3", "kg/m^3"},
      {dim::kAngle, "angle", "30 deg", "rad"},
      {kMass, "mass", "1 kg", "kg"},
      {Dim{0, 1, -1, 0}, "velocity", "1 m/s", "m/s"},
      {Dim{1, -2, -2, 0}, "pressure gradient", "0.7 psi/ft", "Pa/m"},
      {Dim{0, 0, -1, 0}, "rate per time", "0.1 1/s", "1/s"},
      {Dim{1, 1, -2, 0}, "force", "1 N", "N"},
      {Dim{1, 2, -2, 0}, "energy", "1 J", "J"},
      {Dim{1, 0, -2, 0}, "energy per area", "100 J/m^2", "J/m^2"},
  };
  return table;
}

const DimName* find_dim(const Dim& d) {
  for (const auto& n : dim_names())
    if (n.dim == d) return &n;
  return nullptr;
}

std::string with_article(const std::string& name) {
  const char c = name.empty() ? 'x' : name[0];
  const bool vowel = c == 'a' || c == 'e' || c == 'i' || c == 'o' || c == 'u';
  return (vowel ? "an " : "a ") + name;
}

// Product of SI base units ("kg*m^-1*s^-3"), always parseable by parse_quantity.
std::string base_units(const Dim& d) {
  std::string s;
  auto term = [&](const char* sym, int e) {
    if (e == 0) return;
    if (!s.empty()) s += "*";
    s += sym;
    if (e != 1) s += "^" + std::to_string(e);
  };
  term("kg", d.mass);
  term("m", d.length);
  term("s", d.time);
  term("rad", d.angle);
  return s;
}

// Name without article: "pressure", "pressure/time", or nullopt.
std::optional<std::string> plain_name(const Dim& d) {
  if (const DimName* n = find_dim(d)) return std::string(n->name);
  const std::pair<Dim, const char*> factors[] = {{dim::kTime, "time"}, {dim::kLength, "length"}};
  for (const auto& [f, fname] : factors)
    for (const auto& n : dim_names()) {
      if (n.dim == dim::kNone) continue;
      if (add(n.dim, f, -1) == d) return std::string(n.name) + "/" + fname;
      if (add(n.dim, f, 1) == d) return std::string(n.name) + "*" + fname;
    }
  return std::nullopt;
}

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

enum class Failure { kNone, kNoNumber, kOther };

std::optional<Quantity> parse(const std::string& raw, std::string* error, Failure* failure) {
  auto fail = [&](Failure f, const std::string& msg) -> std::optional<Quantity> {
    if (error) *error = msg;
    if (failure) *failure = f;
    return std::nullopt;
  };
  const std::string text = trim(raw);
  const std::string quoted = "\"" + raw + "\"";
  if (text.empty()) return fail(Failure::kNoNumber, "empty value, expected a number");

  // The number: [sign] digits [. digits] [e [sign] digits]; no hex, nan or inf.
  std::size_t pos = 0;
  if (text[pos] == '+' || text[pos] == '-') ++pos;
  {
    std::string rest = lower(text.substr(pos));
    if (!rest.empty() && rest[0] == '.') rest.erase(0, 1);
    if (rest.compare(0, 3, "nan") == 0 || rest.compare(0, 3, "inf") == 0)
      return fail(Failure::kOther, "not a finite number: " + quoted +
                                       " (NaN and infinity are not "
                                       "allowed)");
  }
  std::size_t digits = 0;
  while (pos < text.size() && std::isdigit(static_cast<unsigned char>(text[pos]))) ++pos, ++digits;
  if (pos < text.size() && text[pos] == '.') {
    ++pos;
    while (pos < text.size() && std::isdigit(static_cast<unsigned char>(text[pos])))
      ++pos, ++digits;
  }
  if (digits == 0) return fail(Failure::kNoNumber, "cannot read " + quoted + " as a number");
  if (pos < text.size() && (text[pos] == 'e' || text[pos] == 'E')) {
    std::size_t p = pos + 1;
    if (p < text.size() && (text[p] == '+' || text[p] == '-')) ++p;
    if (p < text.size() && std::isdigit(static_cast<unsigned char>(text[p]))) {
      while (p < text.size() && std::isdigit(static_cast<unsigned char>(text[p]))) ++p;
      pos = p;
    }
  }
  const std::string number = text.substr(0, pos);
  const double value = std::strtod(number.c_str(), nullptr);
  if (!std::isfinite(value)) return fail(Failure::kOther, "number out of range in " + quoted);

  // The unit expression.
  double factor = 1.0;
  Dim d{};
  bool denominator = false;
  bool expect_factor = true;  // after a separator or '/'
  bool any_separator = false;
  char last_op = 0;
  while (true) {
    while (pos < text.size() && std::isspace(static_cast<unsigned char>(text[pos]))) ++pos;
    if (pos >= text.size()) break;
    const char c = text[pos];
    if (c == '*' || c == '.' || c == '/') {
      if (expect_factor && (last_op != 0 || (c != '/' && !any_separator)))
        return fail(Failure::kOther, std::string("unexpected '") + c + "' in " + quoted);
      if (c == '/') denominator = true;
      expect_factor = true;
      any_separator = true;
      last_op = c;
      ++pos;
      continue;
    }
    std::string symbol;
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '%') {
      while (pos < text.size() &&
             (std::isalpha(static_cast<unsigned char>(text[pos])) || text[pos] == '%'))
        symbol += text[pos++];
    } else if (c == '1' && (pos + 1 >= text.size() ||
                            !std::isdigit(static_cast<unsigned char>(text[pos + 1])))) {
      symbol = "1";
      ++pos;
    } else {
      return fail(Failure::kOther, std::string("unexpected '") + c + "' in " + quoted +
                                       " (units are written like 'MPa', 'm^2/s', '1/psi')");
    }
    int power = 1;
    if (pos < text.size() && text[pos] == '^') {
      std::size_t p = pos + 1;
      int sign = 1;
      if (p < text.size() && (text[p] == '-' || text[p] == '+')) sign = text[p++] == '-' ? -1 : 1;
      std::size_t start = p;
      while (p < text.size() && std::isdigit(static_cast<unsigned char>(text[p]))) ++p;
      if (p == start || p - start > 3 ||
          (p < text.size() && (text[p] == '.' && p + 1 < text.size() &&
                               std::isdigit(static_cast<unsigned char>(text[p + 1])))))
        return fail(Failure::kOther, "bad power after '" + symbol + "^' in " + quoted +
                                         " (only integer powers such as 'm^2' or 's^-1')");
      power = sign * std::atoi(text.substr(start, p - start).c_str());
      pos = p;
    } else if (pos < text.size() && std::isdigit(static_cast<unsigned char>(text[pos]))) {
      return fail(Failure::kOther, "write powers with '^' in " + quoted + ", e.g. '" + symbol +
                                       "^" + text[pos] + "'");
    }
    if (symbol != "1") {
      const UnitDef* u = find_unit(symbol);
      if (!u && symbol == "mPa")
        return fail(Failure::kOther,
                    "'mPa' (millipascal) in " + quoted +
                        " is not accepted, to avoid confusion with 'MPa': write 'MPa', or 'cP' "
                        "for a viscosity (1 mPa s = 1 cP)");
      if (!u) {
        std::string msg = "unknown unit '" + symbol + "' in " + quoted;
        const std::string s = suggest(symbol, unit_symbols());
        if (!s.empty()) {
          msg += "; did you mean '" + s + "'?";
        } else {
          msg += "; known units:";
          for (const auto& known : units()) msg += std::string(" ") + known.symbol;
        }
        return fail(Failure::kOther, msg);
      }
      const int e = denominator ? -power : power;
      for (int i = 0; i < std::abs(e); ++i) factor = e > 0 ? factor * u->si : factor / u->si;
      d = add(d, u->dim, e);
    }
    expect_factor = false;
    last_op = 0;
  }
  if (expect_factor && any_separator)
    return fail(Failure::kOther,
                std::string("unit expression ends with '") + last_op + "' in " + quoted);
  const double si = value * factor;
  if (!std::isfinite(si)) return fail(Failure::kOther, "value out of range: " + quoted);
  if (failure) *failure = Failure::kNone;
  return Quantity{si, d};
}

}  // namespace

std::string describe(const Dim& d) {
  if (const DimName* n = find_dim(d)) return with_article(n->name);
  if (auto name = plain_name(d)) return *name;
  return "a quantity in " + base_units(d);
}

std::string si_unit(const Dim& d) {
  if (const DimName* n = find_dim(d)) return n->si_unit;
  return base_units(d);
}

std::string dimension_example(const Dim& d) {
  if (const DimName* n = find_dim(d)) return n->example;
  return "1 " + base_units(d);
}

std::optional<Quantity> parse_quantity(const std::string& text, std::string* error) {
  return parse(text, error, nullptr);
}

std::optional<double> parse_quantity_as(const std::string& text, const Dim& expected,
                                        std::string* error) {
  const std::string expectation =
      expected == dim::kNone
          ? std::string("expected a number")
          : "expected " + describe(expected) + " (e.g. '" + dimension_example(expected) + "')";
  Failure failure = Failure::kNone;
  std::string why;
  auto q = parse(text, &why, &failure);
  if (!q) {
    if (error) *error = failure == Failure::kNoNumber ? why + "; " + expectation : why;
    return std::nullopt;
  }
  if (q->dim == expected) return q->si;
  const std::string quoted = "\"" + trim(text) + "\"";
  if (error) {
    if (q->dim == dim::kNone && expected != dim::kNone)
      *error = "needs a unit: " + expectation + ", got the bare number " + quoted;
    else if (expected == dim::kNone)
      *error = "expected a dimensionless number without a unit, got " + quoted + " which is " +
               describe(q->dim);
    else
      *error = expectation + ", got " + quoted + " which is " + describe(q->dim);
  }
  return std::nullopt;
}

std::optional<Quantity> unit_value(const std::string& symbol) {
  if (const UnitDef* u = find_unit(symbol)) return Quantity{u->si, u->dim};
  return std::nullopt;
}

}  // namespace common
