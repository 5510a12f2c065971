#include "common/error.hpp"

namespace common {
namespace {

// "FILE:LINE: key.path: message", leaving out the parts that are not known.
std::string compose(const Location& where, const std::string& key_path,
                    const std::string& message) {
  std::string s;
  if (!where.file.empty()) {
    s = where.file;
    if (where.line > 0) s += ":" + std::to_string(where.line);
  } else if (where.line > 0) {
    s = "line " + std::to_string(where.line);
  }
  if (!key_path.empty()) {
    if (!s.empty()) s += ": ";
    s += key_path;
  }
  if (!s.empty()) s += ": ";
  return s + message;
}

}  // namespace

InputError::InputError(const Location& where, const std::string& key_path,
                       const std::string& message)
    : std::runtime_error(compose(where, key_path, message)),
      where_(where),
      key_path_(key_path),
      message_(message) {}

}  // namespace common
