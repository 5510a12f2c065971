#pragma once
#include <string>

namespace common {

// An output folder that only looks complete when the run succeeded. Files are written
// into DIR/.partial-<pid>/ and moved into DIR by commit(); if the object dies without commit()
// (exception, error), the partial folder is removed. DIR itself is created when missing;
// existing result files of an earlier run in DIR are replaced only at commit().
class OutputDir {
 public:
  explicit OutputDir(const std::string& dir);  // throws RunError when not creatable
  ~OutputDir();
  OutputDir(const OutputDir&) = delete;
  OutputDir& operator=(const OutputDir&) = delete;
  // Path to write `name` to now (inside the partial folder).
  std::string path(const std::string& name) const;
  // Moves every file of the partial folder into DIR (rename, same file system).
  void commit();
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_, partial_;
  bool committed_ = false;
};

// Reads a whole file; throws RunError naming the file on failure.
std::string read_file(const std::string& path);
// Writes through "path.tmp" + rename.
void write_file_atomic(const std::string& path, const std::string& contents);
// $XDG_CACHE_HOME/fracpipe or ~/.cache/fracpipe, overridable by FRACPIPE_CACHE; created.
std::string cache_dir();

}  // namespace common
