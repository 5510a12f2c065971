#include "workflows/hash.hpp"

#include <algorithm>
#include <filesystem>
#include <vector>

#include "common/error.hpp"
#include "common/fs.hpp"
#include "common/summary.hpp"

namespace fs = std::filesystem;

namespace workflows {

std::string content_hash(const std::string& path) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec)) return common::sha256_hex(common::read_file(path));
  if (!fs::is_directory(path, ec)) throw common::RunError("no such file or folder: " + path);
  std::vector<std::string> lines;
  fs::recursive_directory_iterator it(path, fs::directory_options::follow_directory_symlink, ec),
      end;
  if (ec) throw common::RunError("cannot read folder " + path + ": " + ec.message());
  for (; it != end; it.increment(ec)) {
    if (ec) throw common::RunError("cannot read folder " + path + ": " + ec.message());
    const std::string name = it->path().filename().string();
    if (name.rfind(".partial-", 0) == 0) {
      if (it->is_directory()) it.disable_recursion_pending();
      continue;
    }
    const std::string rel = fs::relative(it->path(), path).generic_string();
    if (it->is_directory())
      lines.push_back("d " + rel);
    else
      lines.push_back("f " + rel + " " +
                      common::sha256_hex(common::read_file(it->path().string())));
  }
  std::sort(lines.begin(), lines.end());
  std::string all;
  for (const auto& l : lines) all += l + "\n";
  return common::sha256_hex(all);
}

}  // namespace workflows
