#include "common/fs.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "common/error.hpp"

namespace fs = std::filesystem;

namespace common {
namespace {

const char kPartialPrefix[] = ".partial-";

// Removes DIR/.partial-<pid> folders left behind by processes that no longer exist.
void remove_stale_partials(const fs::path& dir) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(kPartialPrefix, 0) != 0) continue;
    const std::string digits = name.substr(sizeof(kPartialPrefix) - 1);
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    const long pid = std::strtol(digits.c_str(), nullptr, 10);
    if (pid <= 0 || pid == static_cast<long>(getpid())) continue;
    if (kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      std::error_code rm;
      fs::remove_all(it->path(), rm);
    }
  }
}

}  // namespace

OutputDir::OutputDir(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw RunError("cannot create output folder " + dir + ": " +
                   (ec ? ec.message() : std::string("exists and is not a folder")));
  remove_stale_partials(dir);
  partial_ = (fs::path(dir) / (kPartialPrefix + std::to_string(getpid()))).string();
  fs::remove_all(partial_, ec);
  ec.clear();
  fs::create_directory(partial_, ec);
  if (ec) throw RunError("cannot create " + partial_ + ": " + ec.message());
}

OutputDir::~OutputDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(partial_, ec);
}

std::string OutputDir::path(const std::string& name) const {
  if (committed_) throw RunError("OutputDir " + dir_ + ": path() after commit()");
  const fs::path p = fs::path(partial_) / name;
  if (p.has_parent_path() && p.parent_path() != fs::path(partial_)) {
    std::error_code ec;
    fs::create_directories(p.parent_path(), ec);
    if (ec) throw RunError("cannot create " + p.parent_path().string() + ": " + ec.message());
  }
  return p.string();
}

void OutputDir::commit() {
  if (committed_) return;
  std::error_code ec;
  std::vector<fs::path> entries;
  for (fs::directory_iterator it(partial_, ec), end; !ec && it != end; it.increment(ec))
    entries.push_back(it->path());
  if (ec) throw RunError("cannot list " + partial_ + ": " + ec.message());
  // summary.json goes last: its presence marks a complete result.
  std::stable_partition(entries.begin(), entries.end(),
                        [](const fs::path& p) { return p.filename() != "summary.json"; });
  for (const auto& from : entries) {
    const fs::path to = fs::path(dir_) / from.filename();
    if (fs::is_directory(to, ec) && !fs::is_directory(from)) fs::remove_all(to, ec);
    if (fs::is_directory(from) && fs::exists(to, ec)) fs::remove_all(to, ec);
    ec.clear();
    fs::rename(from, to, ec);
    if (ec)
      throw RunError("cannot move " + from.string() + " to " + to.string() + ": " + ec.message());
  }
  fs::remove_all(partial_, ec);
  committed_ = true;
}

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw RunError("cannot read " + path + ": it is a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RunError("cannot read " + path + ": " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw RunError("cannot read " + path + ": read error");
  return ss.str();
}

void write_file_atomic(const std::string& path, const std::string& contents) {
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw RunError("cannot write " + tmp + ": " + std::strerror(errno));
  const bool ok = std::fwrite(contents.data(), 1, contents.size(), f) == contents.size() &&
                  std::fflush(f) == 0 && fsync(fileno(f)) == 0;
  const int saved = errno;
  if (std::fclose(f) != 0 || !ok) {
    std::remove(tmp.c_str());
    throw RunError("cannot write " + tmp + ": " + std::strerror(ok ? errno : saved));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    std::remove(tmp.c_str());
    throw RunError("cannot rename " + tmp + " to " + path + ": " + std::strerror(err));
  }
}

std::string cache_dir() {
  fs::path dir;
  if (const char* env = std::getenv("FRACPIPE_CACHE"); env && *env) {
    dir = env;
  } else if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) {
    dir = fs::path(xdg) / "fracpipe";
  } else if (const char* home = std::getenv("HOME"); home && *home) {
    dir = fs::path(home) / ".cache" / "fracpipe";
  } else {
    dir = fs::temp_directory_path() / ("fracpipe-cache-" + std::to_string(getuid()));
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw RunError("cannot create cache folder " + dir.string() + ": " +
                   (ec ? ec.message() : std::string("not a folder")));
  return dir.string();
}

}  // namespace common
