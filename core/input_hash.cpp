#include "core/input_hash.h"

#include <algorithm>
#include <filesystem>

#include "core/file_digest_cache.h"
#include "core/sha256.h"

namespace mg {
namespace fs = std::filesystem;

std::string hash_input_path(const std::string& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    std::vector<std::string> rows;
    for (auto it = fs::recursive_directory_iterator(path, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (!it->is_regular_file(ec)) continue;
      auto mtime = fs::last_write_time(it->path(), ec).time_since_epoch().count();
      // lexically: the iterator's paths lie under `path` (fs::relative would resolve
      // every component of every entry again).
      rows.push_back(it->path().lexically_relative(path).string() + "\t" +
                     std::to_string(it->file_size(ec)) + "\t" + std::to_string(mtime));
    }
    std::sort(rows.begin(), rows.end());
    Sha256 h;
    for (const auto& r : rows) h.update(r + "\n");
    return "dir:" + h.hex();
  }
  if (!fs::exists(path, ec)) return "missing";
  return cached_sha256_file(path);
}

std::map<std::string, std::string> hash_input_paths(const std::vector<std::string>& paths) {
  std::map<std::string, std::string> out;
  for (const std::string& p : paths) out[p] = hash_input_path(p);
  return out;
}

}  // namespace mg
