#pragma once
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/units.hpp"

namespace common {

// Declared configuration keys (deal.II ParameterHandler style): every key the input may
// contain is declared once with its kind, default, range and a line of documentation.
// Paths use '.' between map keys and "[]" for the items of a list of maps, e.g.
// "cracks[].length".
enum class Kind {
  kNumber,    // dimensionless real
  kInteger,   // integer
  kBool,      // true/false
  kString,    // free text, or one of `choices` when given
  kQuantity,  // number with a unit of dimension `dim`, stored in SI
  kVector,    // fixed-length list of quantities of dimension `dim` (`length` entries)
  kList,      // list of maps; its items' keys are declared as "path[].key"
  kSection,   // a map whose keys are declared below it
};

struct KeyDecl {
  std::string path;
  Kind kind = Kind::kNumber;
  Dim dim{};       // kQuantity and kVector
  int length = 2;  // kVector
  bool required = false;
  std::optional<std::string> default_text;  // as the user would write it: "48 MPa", "true"
  std::optional<double> min, max;           // in SI; inclusive unless *_exclusive
  bool min_exclusive = false, max_exclusive = false;
  std::vector<std::string> choices;  // kString
  std::string doc;
};

class Schema {
 public:
  // Fluent helpers; each returns the declaration for further adjustment.
  KeyDecl& section(const std::string& path, const std::string& doc);
  KeyDecl& list(const std::string& path, const std::string& doc);
  KeyDecl& number(const std::string& path, std::optional<double> def, const std::string& doc);
  KeyDecl& integer(const std::string& path, std::optional<long> def, const std::string& doc);
  KeyDecl& boolean(const std::string& path, std::optional<bool> def, const std::string& doc);
  KeyDecl& string(const std::string& path, std::optional<std::string> def, const std::string& doc);
  KeyDecl& choice(const std::string& path, std::vector<std::string> choices,
                  std::optional<std::string> def, const std::string& doc);
  KeyDecl& quantity(const std::string& path, Dim d, std::optional<std::string> def,
                    const std::string& doc);
  KeyDecl& vector(const std::string& path, Dim d, int length, std::optional<std::string> def,
                  const std::string& doc);

  const KeyDecl* find(const std::string& path) const;
  const std::vector<KeyDecl>& keys() const { return keys_; }
  // Markdown reference table of all keys (docs/ is generated from this).
  std::string reference_markdown(const std::string& title) const;

 private:
  KeyDecl& add(KeyDecl d);
  // Note: the reference returned by the helpers is valid until the next declaration.
  std::vector<KeyDecl> keys_;
  std::vector<std::string> implicit_;  // parents created implicitly by a child's path
};

// A validated document. All lookups take the declared path with concrete indices for
// lists ("cracks[2].length"); values come back in SI. Looking up an undeclared path is a
// programming error (std::logic_error). Missing optional keys return their default.
class Config {
 public:
  // Parse and validate. Throws InputError naming file, line and key for: unreadable file,
  // empty file, YAML syntax error, a top level that is not a map, unknown keys (with a
  // "did you mean" suggestion), missing required keys, wrong kinds, wrong unit dimension,
  // values outside range, NaN/Inf, strings not among the choices.
  static Config load_file(const std::string& path, const Schema& schema);
  static Config load_string(const std::string& text, const std::string& name, const Schema& schema);

  bool has(const std::string& path) const;  // given explicitly in the input
  double number(const std::string& path) const;
  long integer(const std::string& path) const;
  bool boolean(const std::string& path) const;
  std::string string(const std::string& path) const;
  double quantity(const std::string& path) const;
  std::vector<double> vector(const std::string& path) const;
  std::size_t list_size(const std::string& path) const;  // 0 when absent

  // Location of a key (of its value) for error messages about combinations of values;
  // falls back to the file with line 0 when the key was not given.
  Location location(const std::string& path) const;
  // Convenience: an InputError located at `path`.
  InputError error(const std::string& path, const std::string& message) const;

  const std::string& file() const { return file_; }
  const std::string& text() const { return text_; }  // the input as read, for provenance
  // The effective configuration (defaults filled in) as YAML text, for the log/output.
  std::string effective_yaml() const;

 private:
  struct Value {
    Kind kind;
    double num = 0;
    std::string str;
    std::vector<double> vec;
    bool explicit_ = false;
    int line = 0;
  };
  struct Loader;  // parsing and validation (config.cpp)
  const Value& get(const std::string& path, Kind kind) const;
  Schema schema_;
  std::string file_, text_;
  std::map<std::string, Value> values_;            // concrete path -> value
  std::map<std::string, std::size_t> list_sizes_;  // concrete list path -> size
  std::map<std::string, int> lines_;               // concrete path -> line
};

// Closest candidate by edit distance, or "" when none is close enough (for "did you mean").
std::string suggest(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace common
