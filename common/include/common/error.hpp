#pragma once
#include <stdexcept>
#include <string>

namespace common {

// Where a value came from: file name and 1-based line (0 when unknown).
struct Location {
  std::string file;
  int line = 0;
};

// Invalid user input. what() is "FILE:LINE: key.path: message" (the parts that are known).
// Mains turn it into exit status 2.
class InputError : public std::runtime_error {
 public:
  InputError(const Location& where, const std::string& key_path, const std::string& message);
  const Location& where() const { return where_; }
  const std::string& key_path() const { return key_path_; }
  const std::string& message() const { return message_; }

 private:
  Location where_;
  std::string key_path_;
  std::string message_;
};

// A failure while running (solver breakdown, I/O error, external program failed).
// Mains turn it into exit status 1.
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace common
