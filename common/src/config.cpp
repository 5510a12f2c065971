#include "common/config.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

namespace common {
namespace {

// ---- paths -------------------------------------------------------------------------------

// The map a declared path lives in: "" (top level), "rock" (a section) or "cracks[]" (the
// items of a list).
std::string container_of(const std::string& path) {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? std::string() : path.substr(0, dot);
}

std::string last_name(const std::string& path) {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? path : path.substr(dot + 1);
}

// "cracks[2].length" -> "cracks[].length".
std::string strip_indices(const std::string& path) {
  std::string out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    out += path[i];
    if (path[i] == '[') {
      std::size_t j = i + 1;
      while (j < path.size() && std::isdigit(static_cast<unsigned char>(path[j]))) ++j;
      if (j < path.size() && path[j] == ']') i = j - 1;
    }
  }
  return out;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

// Optimal string alignment distance (Levenshtein plus adjacent transpositions).
std::size_t edit_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

// ---- formatting --------------------------------------------------------------------------

std::string fmt_num(double x) {
  std::string s = fmt::format("{}", x);
  if (s.size() > 12) s = fmt::format("{:.6g}", x);
  return s;
}

std::string quoted(const std::string& s) {
  return "\"" + s + "\"";
}

std::string yaml_quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string choice_list(const std::vector<std::string>& choices) {
  std::string s;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    if (i) s += i + 1 == choices.size() ? " or " : ", ";
    s += "'" + choices[i] + "'";
  }
  return s;
}

std::string kind_name(Kind k) {
  switch (k) {
    case Kind::kNumber:
      return "number";
    case Kind::kInteger:
      return "integer";
    case Kind::kBool:
      return "bool";
    case Kind::kString:
      return "string";
    case Kind::kQuantity:
      return "quantity";
    case Kind::kVector:
      return "vector";
    case Kind::kList:
      return "list";
    case Kind::kSection:
      return "section";
  }
  return "?";
}

// What a key wants, for messages: "expected a pressure (e.g. '48 MPa')".
std::string expectation(const KeyDecl& d) {
  switch (d.kind) {
    case Kind::kNumber:
      return "expected a number (e.g. '0.25')";
    case Kind::kInteger:
      return "expected an integer (e.g. '3')";
    case Kind::kBool:
      return "expected true or false";
    case Kind::kString:
      return d.choices.empty() ? "expected a text value"
                               : "expected one of " + choice_list(d.choices);
    case Kind::kQuantity:
      if (d.dim == dim::kNone) return "expected a number (e.g. '0.25')";
      return "expected " + describe(d.dim) + " (e.g. '" + dimension_example(d.dim) + "')";
    case Kind::kVector: {
      std::string ex;
      for (int i = 0; i < d.length; ++i) ex += (i ? ", " : "") + dimension_example(d.dim);
      return "expected a list of " + std::to_string(d.length) + " values, each " +
             (d.dim == dim::kNone ? std::string("a number") : describe(d.dim)) + " (e.g. '[" + ex +
             "]')";
    }
    case Kind::kList:
      return "expected a list of maps (one '- key: value' item per entry)";
    case Kind::kSection:
      return "expected a map of settings ('key: value' lines)";
  }
  return "";
}

std::string what_node(const YAML::Node& n) {
  if (n.IsMap()) return "a map";
  if (n.IsSequence()) return "a list";
  if (n.IsScalar()) return quoted(n.Scalar());
  return "nothing";
}

int line_of(const YAML::Node& n, int fallback) {
  const int line = n.Mark().line;
  return line >= 0 ? line + 1 : fallback;
}

// Unit in which a key's default is written ("MPa" for "48 MPa"), "" when none.
std::string default_unit(const KeyDecl& d) {
  if (!d.default_text || (d.kind != Kind::kQuantity && d.kind != Kind::kVector)) return "";
  std::string text = trim(*d.default_text);
  if (d.kind == Kind::kVector) {
    if (!text.empty() && text.front() == '[') text.erase(0, 1);
    text = trim(text.substr(0, text.find_first_of(",]")));
  }
  std::size_t p = 0;
  if (p < text.size() && (text[p] == '+' || text[p] == '-')) ++p;
  while (p < text.size() && (std::isdigit(static_cast<unsigned char>(text[p])) || text[p] == '.'))
    ++p;
  if (p < text.size() && (text[p] == 'e' || text[p] == 'E') && p + 1 < text.size() &&
      (std::isdigit(static_cast<unsigned char>(text[p + 1])) || text[p + 1] == '-' ||
       text[p + 1] == '+')) {
    p += 2;
    while (p < text.size() && std::isdigit(static_cast<unsigned char>(text[p]))) ++p;
  }
  return trim(text.substr(p));
}

// A bound (SI) written in the unit of the default, or in SI.
std::string format_bound(const KeyDecl& d, double si) {
  if (d.kind == Kind::kInteger) return fmt_num(si);
  if ((d.kind != Kind::kQuantity && d.kind != Kind::kVector) || d.dim == dim::kNone)
    return fmt_num(si);
  const std::string unit = default_unit(d);
  if (!unit.empty()) {
    std::string err;
    if (auto q = parse_quantity("1 " + unit, &err); q && q->dim == d.dim && q->si != 0)
      return fmt_num(si / q->si) + " " + unit;
  }
  return fmt_num(si) + " " + si_unit(d.dim);
}

std::string range_text(const KeyDecl& d) {
  std::string s;
  if (d.min) s += (d.min_exclusive ? "> " : ">= ") + format_bound(d, *d.min);
  if (d.max)
    s += (s.empty() ? "" : ", ") + std::string(d.max_exclusive ? "< " : "<= ") +
         format_bound(d, *d.max);
  return s;
}

// ---- values ------------------------------------------------------------------------------

struct Parsed {
  double num = 0;
  std::string str;
  std::vector<double> vec;
};

[[noreturn]] void fail(const std::string& file, int line, const std::string& key,
                       const std::string& message) {
  throw InputError(Location{file, line}, key, message);
}

void check_range(const KeyDecl& d, double v, const std::string& text, const std::string& file,
                 int line, const std::string& key) {
  const bool low = d.min && (d.min_exclusive ? !(v > *d.min) : !(v >= *d.min));
  const bool high = d.max && (d.max_exclusive ? !(v < *d.max) : !(v <= *d.max));
  if (!low && !high) return;
  std::string bound = low ? (d.min_exclusive ? "> " : ">= ") + format_bound(d, *d.min)
                          : (d.max_exclusive ? "< " : "<= ") + format_bound(d, *d.max);
  std::string msg = "out of range: must be " + bound + ", got " + quoted(text);
  if (d.min && d.max) msg += " (allowed: " + range_text(d) + ")";
  fail(file, line, key, msg);
}

std::optional<long> parse_long(const std::string& raw) {
  const std::string s = trim(raw);
  std::size_t p = 0;
  if (p < s.size() && (s[p] == '+' || s[p] == '-')) ++p;
  if (p == s.size()) return std::nullopt;
  for (std::size_t i = p; i < s.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(s[i]))) return std::nullopt;
  errno = 0;
  const long v = std::strtol(s.c_str(), nullptr, 10);
  if (errno == ERANGE) return std::nullopt;
  return v;
}

std::optional<bool> parse_bool(const std::string& raw) {
  const std::string s = lower(trim(raw));
  if (s == "true" || s == "yes" || s == "on") return true;
  if (s == "false" || s == "no" || s == "off") return false;
  return std::nullopt;
}

// Parses the YAML value of a leaf key (also used for defaults). Throws InputError.
Parsed parse_value(const KeyDecl& d, const YAML::Node& node, const std::string& file, int line,
                   const std::string& key) {
  Parsed out;
  if (d.kind == Kind::kVector) {
    if (!node.IsSequence()) fail(file, line, key, expectation(d) + ", got " + what_node(node));
    if (node.size() != static_cast<std::size_t>(d.length))
      fail(file, line, key,
           "wrong length: " + expectation(d) + ", got " + std::to_string(node.size()) +
               (node.size() == 1 ? " value" : " values"));
    for (std::size_t i = 0; i < node.size(); ++i) {
      const YAML::Node item = node[i];
      const int item_line = line_of(item, line);
      const std::string item_key = key + "[" + std::to_string(i) + "]";
      if (!item.IsScalar())
        fail(file, item_line, item_key, "expected " + describe(d.dim) + ", got " + what_node(item));
      std::string err;
      auto v = parse_quantity_as(item.Scalar(), d.dim, &err);
      if (!v) fail(file, item_line, item_key, err);
      check_range(d, *v, item.Scalar(), file, item_line, item_key);
      out.vec.push_back(*v);
    }
    return out;
  }
  if (!node.IsScalar()) fail(file, line, key, expectation(d) + ", got " + what_node(node));
  const std::string text = node.Scalar();
  switch (d.kind) {
    case Kind::kNumber:
    case Kind::kQuantity: {
      std::string err;
      auto v = parse_quantity_as(text, d.kind == Kind::kNumber ? dim::kNone : d.dim, &err);
      if (!v && err.find("not a finite number") != std::string::npos) err += "; " + expectation(d);
      if (!v) fail(file, line, key, err);
      check_range(d, *v, text, file, line, key);
      out.num = *v;
      break;
    }
    case Kind::kInteger: {
      std::string err;
      auto v = parse_long(text);
      if (!v) {
        const std::string t = lower(trim(text));
        if (t.find("nan") != std::string::npos || t.find("inf") != std::string::npos)
          fail(file, line, key, "not a finite number: " + quoted(text) + "; " + expectation(d));
        fail(file, line, key, expectation(d) + ", got " + quoted(text));
      }
      check_range(d, static_cast<double>(*v), text, file, line, key);
      out.num = static_cast<double>(*v);
      out.str = std::to_string(*v);
      break;
    }
    case Kind::kBool: {
      auto v = parse_bool(text);
      if (!v) fail(file, line, key, expectation(d) + ", got " + quoted(text));
      out.num = *v ? 1 : 0;
      break;
    }
    case Kind::kString: {
      if (!d.choices.empty() &&
          std::find(d.choices.begin(), d.choices.end(), text) == d.choices.end()) {
        std::string msg = expectation(d) + ", got " + quoted(text);
        const std::string s = suggest(text, d.choices);
        if (!s.empty()) msg += "; did you mean '" + s + "'?";
        fail(file, line, key, msg);
      }
      out.str = text;
      break;
    }
    default:
      throw std::logic_error("config: parse_value on a non-leaf key " + key);
  }
  return out;
}

bool is_leaf(Kind k) {
  return k != Kind::kList && k != Kind::kSection;
}

// The default of a key, parsed by the same code as input. Throws std::logic_error.
Parsed parse_default(const KeyDecl& d) {
  const std::string where =
      "config schema: bad default '" + *d.default_text + "' for key '" + d.path + "': ";
  try {
    if (d.kind == Kind::kString) {
      YAML::Node n(*d.default_text);
      return parse_value(d, n, "", 0, d.path);
    }
    return parse_value(d, YAML::Load(*d.default_text), "", 0, d.path);
  } catch (const InputError& e) {
    throw std::logic_error(where + e.message());
  } catch (const YAML::Exception& e) {
    throw std::logic_error(where + e.what());
  }
}

}  // namespace

// ---- suggest -----------------------------------------------------------------------------

std::string suggest(const std::string& word, const std::vector<std::string>& candidates) {
  for (const auto& c : candidates)
    if (lower(c) == lower(word)) return c;
  std::string best;
  std::size_t best_d = SIZE_MAX;
  const std::size_t limit = std::max<std::size_t>(2, word.size() / 3);
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(word, c);
    if (d <= limit && d < std::min(word.size(), c.size()) && d < best_d) {
      best = c;
      best_d = d;
    }
  }
  return best;
}

// ---- Schema ------------------------------------------------------------------------------

KeyDecl& Schema::add(KeyDecl d) {
  const std::string& p = d.path;
  if (p.empty() || p.front() == '.' || p.back() == '.' || p.find("..") != std::string::npos ||
      p.find(' ') != std::string::npos || (p.size() >= 2 && p.compare(p.size() - 2, 2, "[]") == 0))
    throw std::logic_error("config schema: bad key path '" + p + "'");
  if (d.kind == Kind::kVector && d.length < 1)
    throw std::logic_error("config schema: vector '" + p + "' needs length >= 1");
  if (d.default_text && is_leaf(d.kind)) parse_default(d);  // early check; ranges at load

  // Parents: "a.b" needs section "a"; "a[].b" needs list "a". Created when not declared.
  const std::string container = container_of(p);
  if (!container.empty()) {
    const bool in_list =
        container.size() > 2 && container.compare(container.size() - 2, 2, "[]") == 0;
    const std::string parent = in_list ? container.substr(0, container.size() - 2) : container;
    const Kind want = in_list ? Kind::kList : Kind::kSection;
    if (const KeyDecl* existing = find(parent)) {
      if (existing->kind != want)
        throw std::logic_error("config schema: '" + p + "' needs '" + parent + "' to be a " +
                               kind_name(want) + ", but it is declared as " +
                               kind_name(existing->kind));
    } else {
      KeyDecl implicit;
      implicit.path = parent;
      implicit.kind = want;
      add(implicit);
      implicit_.push_back(parent);
    }
  }

  for (auto& k : keys_) {
    if (k.path != p) continue;
    auto it = std::find(implicit_.begin(), implicit_.end(), p);
    if (it == implicit_.end() || k.kind != d.kind)
      throw std::logic_error("config schema: key '" + p + "' declared twice");
    implicit_.erase(it);
    k = std::move(d);
    return k;
  }
  keys_.push_back(std::move(d));
  return keys_.back();
}

namespace {
KeyDecl make(const std::string& path, Kind kind, const std::string& doc) {
  KeyDecl d;
  d.path = path;
  d.kind = kind;
  d.doc = doc;
  return d;
}
}  // namespace

KeyDecl& Schema::section(const std::string& path, const std::string& doc) {
  return add(make(path, Kind::kSection, doc));
}

KeyDecl& Schema::list(const std::string& path, const std::string& doc) {
  return add(make(path, Kind::kList, doc));
}

KeyDecl& Schema::number(const std::string& path, std::optional<double> def,
                        const std::string& doc) {
  KeyDecl d = make(path, Kind::kNumber, doc);
  if (def) d.default_text = fmt::format("{}", *def);
  return add(std::move(d));
}

KeyDecl& Schema::integer(const std::string& path, std::optional<long> def, const std::string& doc) {
  KeyDecl d = make(path, Kind::kInteger, doc);
  if (def) d.default_text = std::to_string(*def);
  return add(std::move(d));
}

KeyDecl& Schema::boolean(const std::string& path, std::optional<bool> def, const std::string& doc) {
  KeyDecl d = make(path, Kind::kBool, doc);
  if (def) d.default_text = *def ? "true" : "false";
  return add(std::move(d));
}

KeyDecl& Schema::string(const std::string& path, std::optional<std::string> def,
                        const std::string& doc) {
  KeyDecl d = make(path, Kind::kString, doc);
  d.default_text = std::move(def);
  return add(std::move(d));
}

KeyDecl& Schema::choice(const std::string& path, std::vector<std::string> choices,
                        std::optional<std::string> def, const std::string& doc) {
  if (choices.empty())
    throw std::logic_error("config schema: choice '" + path + "' has no choices");
  KeyDecl d = make(path, Kind::kString, doc);
  d.choices = std::move(choices);
  d.default_text = std::move(def);
  return add(std::move(d));
}

KeyDecl& Schema::quantity(const std::string& path, Dim dm, std::optional<std::string> def,
                          const std::string& doc) {
  KeyDecl d = make(path, Kind::kQuantity, doc);
  d.dim = dm;
  d.default_text = std::move(def);
  return add(std::move(d));
}

KeyDecl& Schema::vector(const std::string& path, Dim dm, int length, std::optional<std::string> def,
                        const std::string& doc) {
  KeyDecl d = make(path, Kind::kVector, doc);
  d.dim = dm;
  d.length = length;
  d.default_text = std::move(def);
  return add(std::move(d));
}

const KeyDecl* Schema::find(const std::string& path) const {
  for (const auto& k : keys_)
    if (k.path == path) return &k;
  return nullptr;
}

std::string Schema::reference_markdown(const std::string& title) const {
  auto cell = [](std::string s) {
    std::string out;
    for (char c : s) {
      if (c == '|')
        out += "\\|";
      else if (c == '\n')
        out += ' ';
      else
        out += c;
    }
    return out;
  };
  std::string md = "# " + title + "\n\n";
  md += "| key | kind/unit | default | range/choices | doc |\n";
  md += "|---|---|---|---|---|\n";
  for (const auto& k : keys_) {
    std::string kind;
    switch (k.kind) {
      case Kind::kQuantity:
        kind = k.dim == dim::kNone ? "number"
                                   : describe(k.dim).substr(describe(k.dim).find(' ') + 1) + " [" +
                                         si_unit(k.dim) + "]";
        break;
      case Kind::kVector:
        kind = std::to_string(k.length) + " x " +
               (k.dim == dim::kNone ? std::string("number")
                                    : describe(k.dim).substr(describe(k.dim).find(' ') + 1) + " [" +
                                          si_unit(k.dim) + "]");
        break;
      case Kind::kString:
        kind = k.choices.empty() ? "string" : "choice";
        break;
      case Kind::kList:
        kind = "list of maps";
        break;
      default:
        kind = kind_name(k.kind);
    }
    std::string def = k.required       ? "**required**"
                      : k.default_text ? "`" + *k.default_text + "`"
                                       : "";
    if (k.kind == Kind::kSection || k.kind == Kind::kList) def = k.required ? def : "";
    std::string range;
    if (!k.choices.empty()) {
      for (std::size_t i = 0; i < k.choices.size(); ++i)
        range += (i ? ", " : "") + std::string("`") + k.choices[i] + "`";
    } else {
      range = range_text(k);
    }
    md += "| `" + k.path + "` | " + cell(kind) + " | " + cell(def) + " | " + cell(range) + " | " +
          cell(k.doc) + " |\n";
  }
  return md;
}

// ---- Config loading ----------------------------------------------------------------------

struct Config::Loader {
  Config& cfg;
  std::map<std::string, Parsed> defaults;  // declared path -> parsed default
  std::map<std::string, int> null_lines;   // concrete path given as "key:" -> line

  [[noreturn]] void error(int line, const std::string& key, const std::string& msg) {
    fail(cfg.file_, line, key, msg);
  }

  std::vector<const KeyDecl*> children(const std::string& container) const {
    std::vector<const KeyDecl*> out;
    for (const auto& k : cfg.schema_.keys())
      if (container_of(k.path) == container) out.push_back(&k);
    return out;
  }

  void check_schema() {
    for (const auto& k : cfg.schema_.keys()) {
      if (!is_leaf(k.kind) || !k.default_text) continue;
      defaults[k.path] = parse_default(k);  // with ranges
    }
  }

  Value make_value(const KeyDecl& d, const Parsed& p, bool given, int line) {
    Value v;
    v.kind = d.kind;
    v.num = p.num;
    v.str = p.str;
    v.vec = p.vec;
    v.explicit_ = given;
    v.line = line;
    return v;
  }

  void unknown_key(const std::string& name, const std::string& container,
                   const std::string& concrete, int line) {
    std::vector<std::string> names;
    for (const KeyDecl* k : children(container)) names.push_back(last_name(k->path));
    std::string msg = "unknown key '" + name + "'";
    const std::string s = suggest(name, names);
    if (!s.empty()) {
      msg += "; did you mean '" + s + "'?";
    } else {
      std::string elsewhere;
      for (const auto& k : cfg.schema_.keys())
        if (last_name(k.path) == name && container_of(k.path) != container) {
          elsewhere = k.path;
          break;
        }
      if (!elsewhere.empty()) {
        msg += "; '" + name + "' belongs elsewhere ('" + elsewhere + "')";
      } else if (!names.empty() && names.size() <= 20) {
        msg += "; known keys here: ";
        for (std::size_t i = 0; i < names.size(); ++i) msg += (i ? ", " : "") + names[i];
      } else if (names.empty()) {
        msg += "; no keys are expected here";
      }
    }
    error(line, concrete, msg);
  }

  // decl_prefix: "" / "rock." / "cracks[]."; concrete_prefix: "" / "rock." / "cracks[2].".
  void walk_map(const YAML::Node& map, const std::string& decl_prefix,
                const std::string& concrete_prefix) {
    const std::string container =
        decl_prefix.empty() ? "" : decl_prefix.substr(0, decl_prefix.size() - 1);
    std::map<std::string, int> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const YAML::Node key = it->first;
      const YAML::Node value = it->second;
      const int key_line = line_of(key, line_of(map, 0));
      if (!key.IsScalar())
        error(key_line,
              concrete_prefix.empty() ? "(document)"
                                      : concrete_prefix.substr(0, concrete_prefix.size() - 1),
              "keys must be plain names, got " + what_node(key));
      const std::string name = key.Scalar();
      const std::string concrete = concrete_prefix + name;
      const std::string decl_path = decl_prefix + name;
      if (auto s = seen.find(name); s != seen.end())
        error(key_line, concrete,
              "duplicate key (first given on line " + std::to_string(s->second) + ")");
      seen[name] = key_line;
      const KeyDecl* d = cfg.schema_.find(decl_path);
      if (!d) unknown_key(name, container, concrete, key_line);
      if (value.IsNull()) {  // "key:" with nothing counts as missing
        null_lines[concrete] = key_line;
        continue;
      }
      const int line = line_of(value, key_line);
      if (d->kind == Kind::kSection) {
        if (!value.IsMap()) error(line, concrete, expectation(*d) + ", got " + what_node(value));
        cfg.lines_[concrete] = key_line;
        walk_map(value, decl_path + ".", concrete + ".");
      } else if (d->kind == Kind::kList) {
        if (!value.IsSequence())
          error(line, concrete, expectation(*d) + ", got " + what_node(value));
        cfg.lines_[concrete] = key_line;
        for (std::size_t i = 0; i < value.size(); ++i) {
          const YAML::Node item = value[i];
          const std::string item_path = concrete + "[" + std::to_string(i) + "]";
          const int item_line = line_of(item, line);
          if (!item.IsMap())
            error(item_line, item_path,
                  "expected a map of settings for each list item, got " + what_node(item));
          cfg.lines_[item_path] = item_line;
          walk_map(item, decl_path + "[].", item_path + ".");
        }
        cfg.list_sizes_[concrete] = value.size();
      } else {
        const Parsed p = parse_value(*d, value, cfg.file_, line, concrete);
        cfg.values_[concrete] = make_value(*d, p, true, line);
        cfg.lines_[concrete] = line;
      }
    }
  }

  void missing(const KeyDecl& d, const std::string& concrete, int parent_line) {
    auto null = null_lines.find(concrete);
    std::string msg = "missing required key '" + last_name(d.path) + "': " + expectation(d);
    if (null != null_lines.end()) msg += " (the key is given without a value)";
    error(null != null_lines.end() ? null->second : parent_line, concrete, msg);
  }

  // Required keys and defaults. container: declared map ("", "rock", "cracks[]").
  void fill(const std::string& container, const std::string& concrete_prefix, int parent_line) {
    for (const KeyDecl* d : children(container)) {
      const std::string concrete = concrete_prefix + last_name(d->path);
      if (d->kind == Kind::kSection) {
        auto it = cfg.lines_.find(concrete);
        if (d->required && it == cfg.lines_.end()) missing(*d, concrete, parent_line);
        fill(d->path, concrete + ".", it == cfg.lines_.end() ? parent_line : it->second);
      } else if (d->kind == Kind::kList) {
        auto size = cfg.list_sizes_.find(concrete);
        if (size == cfg.list_sizes_.end()) {
          if (d->required) missing(*d, concrete, parent_line);
          continue;
        }
        for (std::size_t i = 0; i < size->second; ++i) {
          const std::string item = concrete + "[" + std::to_string(i) + "]";
          fill(d->path + "[]", item + ".", cfg.lines_[item]);
        }
      } else if (!cfg.values_.count(concrete)) {
        if (d->required) missing(*d, concrete, parent_line);
        if (auto def = defaults.find(d->path); def != defaults.end())
          cfg.values_[concrete] = make_value(*d, def->second, false, 0);
      }
    }
  }
};

Config Config::load_file(const std::string& path, const Schema& schema) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(Location{path, 0}, "", "cannot read the file: it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(Location{path, 0}, "",
                     std::string("cannot read the file: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad())
    throw InputError(Location{path, 0}, "",
                     std::string("cannot read the file: ") + std::strerror(errno));
  return load_string(ss.str(), path, schema);
}

// Line (1-based) of the last '[' or '{' left unclosed in `text`, skipping quoted strings and
// comments, and the key written before it on that line ("" when none); {0, ""} if none.
std::pair<int, std::string> unclosed_bracket(const std::string& text) {
  std::vector<std::pair<int, std::size_t>> stack;  // (line, offset of line start)
  int line = 1;
  std::size_t line_start = 0;
  char quote = 0;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char ch = text[k];
    if (ch == '\n') {
      ++line;
      line_start = k + 1;
      quote = 0;
      continue;
    }
    if (quote) {
      if (ch == quote) quote = 0;
      continue;
    }
    if (ch == '#' && (k == 0 || text[k - 1] == ' ' || text[k - 1] == '\t')) {
      while (k + 1 < text.size() && text[k + 1] != '\n') ++k;
      continue;
    }
    if (ch == '"' || ch == '\'') quote = ch;
    if (ch == '[' || ch == '{') stack.emplace_back(line, line_start);
    if ((ch == ']' || ch == '}') && !stack.empty()) stack.pop_back();
  }
  if (stack.empty()) return {0, ""};
  const auto [l, start] = stack.back();
  const std::size_t end = text.find('\n', start);
  std::string first =
      text.substr(start, end == std::string::npos ? std::string::npos : end - start);
  const std::size_t colon = first.find(':');
  std::string key = colon == std::string::npos ? "" : trim(first.substr(0, colon));
  if (!key.empty() && key[0] == '-') key = trim(key.substr(1));
  return {l, key};
}

Config Config::load_string(const std::string& text, const std::string& name, const Schema& schema) {
  Config cfg;
  cfg.schema_ = schema;
  cfg.file_ = name;
  cfg.text_ = text;
  Loader loader{cfg, {}, {}};
  loader.check_schema();
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    int line = e.mark.line >= 0 ? e.mark.line + 1 : 0;
    std::string key = "(document)";
    // yaml-cpp reports an unclosed '[' or '{' where it gave up (often the next key);
    // point at the bracket that was left open instead.
    if (e.msg.find("flow not found") != std::string::npos) {
      const auto open = unclosed_bracket(text);
      if (open.first > 0) {
        line = open.first;
        if (!open.second.empty()) key = open.second;
      }
    }
    throw InputError(Location{name, line}, key, "not valid YAML: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull())
    throw InputError(Location{name, 1}, "(document)",
                     "the file is empty (or only comments); expected a map of settings "
                     "('key: value' lines)");
  if (!root.IsMap())
    throw InputError(
        Location{name, line_of(root, 1)}, "(document)",
        "expected a map of settings ('key: value' lines) at the top level, got " +
            (root.IsSequence() ? std::string("a list") : "the text " + what_node(root)));
  try {
    loader.walk_map(root, "", "");
    loader.fill("", "", line_of(root, 1));
  } catch (const YAML::Exception& e) {
    throw InputError(Location{name, e.mark.line >= 0 ? e.mark.line + 1 : 0}, "(document)",
                     std::string("cannot read the YAML: ") + e.what());
  }
  return cfg;
}

// ---- Config lookups ----------------------------------------------------------------------

const Config::Value& Config::get(const std::string& path, Kind kind) const {
  const KeyDecl* d = schema_.find(strip_indices(path));
  if (!d) throw std::logic_error("config: undeclared key '" + path + "'");
  auto numeric = [](const KeyDecl& k) {
    return k.kind == Kind::kNumber || k.kind == Kind::kInteger ||
           (k.kind == Kind::kQuantity && k.dim == dim::kNone);
  };
  const bool ok = d->kind == kind || (kind == Kind::kNumber && numeric(*d)) ||
                  (kind == Kind::kQuantity && d->kind == Kind::kNumber);
  if (!ok)
    throw std::logic_error("config: key '" + path + "' is declared as " + kind_name(d->kind) +
                           ", read as " + kind_name(kind));
  auto it = values_.find(path);
  if (it != values_.end()) return it->second;
  // Explain: an index past the end of a list, or an optional key without default.
  for (std::size_t open = path.find('['); open != std::string::npos;
       open = path.find('[', open + 1)) {
    const std::size_t close = path.find(']', open);
    const std::string list = path.substr(0, open);
    const std::size_t index =
        std::strtoul(path.substr(open + 1, close - open - 1).c_str(), nullptr, 10);
    const std::size_t size = list_size(list);
    if (index >= size)
      throw std::logic_error("config: '" + path + "': index " + std::to_string(index) +
                             " is past the end of '" + list + "' (" + std::to_string(size) +
                             " items)");
  }
  throw std::logic_error("config: key '" + path +
                         "' was not given and has no default; check has() first");
}

bool Config::has(const std::string& path) const {
  // A list item "cracks[2]".
  if (!path.empty() && path.back() == ']') {
    const std::size_t open = path.rfind('[');
    const std::string list = path.substr(0, open);
    return std::strtoul(path.substr(open + 1).c_str(), nullptr, 10) < list_size(list);
  }
  const KeyDecl* d = schema_.find(strip_indices(path));
  if (!d) throw std::logic_error("config: undeclared key '" + path + "'");
  if (d->kind == Kind::kSection) return lines_.count(path) > 0;
  if (d->kind == Kind::kList) return list_sizes_.count(path) > 0;
  auto it = values_.find(path);
  return it != values_.end() && it->second.explicit_;
}

double Config::number(const std::string& path) const {
  return get(path, Kind::kNumber).num;
}

long Config::integer(const std::string& path) const {
  const Value& v = get(path, Kind::kInteger);
  return std::strtol(v.str.c_str(), nullptr, 10);
}

bool Config::boolean(const std::string& path) const {
  return get(path, Kind::kBool).num != 0;
}

std::string Config::string(const std::string& path) const {
  return get(path, Kind::kString).str;
}

double Config::quantity(const std::string& path) const {
  return get(path, Kind::kQuantity).num;
}

std::vector<double> Config::vector(const std::string& path) const {
  return get(path, Kind::kVector).vec;
}

std::size_t Config::list_size(const std::string& path) const {
  const KeyDecl* d = schema_.find(strip_indices(path));
  if (!d || d->kind != Kind::kList)
    throw std::logic_error("config: '" + path + "' is not a declared list");
  auto it = list_sizes_.find(path);
  return it == list_sizes_.end() ? 0 : it->second;
}

Location Config::location(const std::string& path) const {
  auto it = lines_.find(path);
  return Location{file_, it == lines_.end() ? 0 : it->second};
}

InputError Config::error(const std::string& path, const std::string& message) const {
  return InputError(location(path), path, message);
}

std::string Config::effective_yaml() const {
  std::string out = "# effective configuration of " + (file_.empty() ? "(input)" : file_) +
                    " (SI units; '# default' marks values not given)\n";
  std::vector<const KeyDecl*> all;
  for (const auto& k : schema_.keys()) all.push_back(&k);
  // Emits the keys of `container` whose concrete prefix is `prefix` at `indent`.
  std::function<std::string(const std::string&, const std::string&, int)> emit =
      [&](const std::string& container, const std::string& prefix, int indent) {
        std::string s;
        const std::string pad(indent, ' ');
        for (const KeyDecl* d : all) {
          if (container_of(d->path) != container) continue;
          const std::string name = last_name(d->path);
          const std::string concrete = prefix + name;
          if (d->kind == Kind::kSection) {
            const std::string body = emit(d->path, concrete + ".", indent + 2);
            s += pad + name + ":" + (body.empty() ? " {}\n" : "\n" + body);
            continue;
          }
          if (d->kind == Kind::kList) {
            auto size = list_sizes_.find(concrete);
            if (size == list_sizes_.end() || size->second == 0) {
              s += pad + name + ": []\n";
              continue;
            }
            s += pad + name + ":\n";
            for (std::size_t i = 0; i < size->second; ++i) {
              std::string body =
                  emit(d->path + "[]", concrete + "[" + std::to_string(i) + "].", indent + 4);
              if (body.empty())
                s += pad + "  - {}\n";
              else {
                body[indent + 2] = '-';
                s += body;
              }
            }
            continue;
          }
          auto it = values_.find(concrete);
          if (it == values_.end()) {
            s += pad + "# " + name + ": (not set)\n";
            continue;
          }
          const Value& v = it->second;
          std::string text;
          const std::string unit = d->kind == Kind::kNumber ? "" : si_unit(d->dim);
          switch (d->kind) {
            case Kind::kNumber:
              text = fmt::format("{}", v.num);
              break;
            case Kind::kInteger:
              text = v.str;
              break;
            case Kind::kBool:
              text = v.num != 0 ? "true" : "false";
              break;
            case Kind::kString:
              text = yaml_quote(v.str);
              break;
            case Kind::kQuantity:
              text = fmt::format("{}", v.num) + (unit.empty() ? "" : " " + unit);
              break;
            case Kind::kVector:
              text = "[";
              for (std::size_t i = 0; i < v.vec.size(); ++i)
                text += (i ? ", " : "") + fmt::format("{}", v.vec[i]) +
                        (unit.empty() ? "" : " " + unit);
              text += "]";
              break;
            default:
              break;
          }
          s += pad + name + ": " + text + (v.explicit_ ? "" : "  # default") + "\n";
        }
        return s;
      };
  return out + emit("", "", 0);
}

}  // namespace common
