#include "dataprep/layout/file_probe.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>

#include "core/error.h"

namespace mg {
namespace fs = std::filesystem;

FileProbe probe_file(const std::string& path) {
  std::error_code ec;
  fs::file_status link = fs::symlink_status(path, ec);
  if (ec || link.type() == fs::file_type::not_found) return {FilePresence::Missing, ""};
  fs::file_status target = fs::status(path, ec);
  if (link.type() == fs::file_type::symlink && (ec || target.type() == fs::file_type::not_found))
    return {FilePresence::Unreadable, "dangling symlink"};
  if (target.type() == fs::file_type::directory) return {FilePresence::Unreadable, "is a directory"};
  if (target.type() != fs::file_type::regular) return {FilePresence::Unreadable, "is not a regular file"};
  if (::access(path.c_str(), R_OK) != 0) return {FilePresence::Unreadable, "no read permission"};
  return {FilePresence::Regular, ""};
}

void require_readable_file(const std::string& path) {
  FileProbe p = probe_file(path);
  if (p.state == FilePresence::Missing) throw bad_input("no such file").file(path);
  if (p.state == FilePresence::Unreadable) throw bad_input("cannot be read: " + p.reason).file(path);
}

std::vector<std::string> list_ids_with_extension(const std::string& dir, const std::string& ext) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw bad_input("no such folder").file(dir);
  std::vector<std::string> ids;
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() <= ext.size() || name.compare(name.size() - ext.size(), ext.size(), ext) != 0)
      continue;
    require_readable_file(it->path().string());
    ids.push_back(name.substr(0, name.size() - ext.size()));
  }
  if (ec) throw bad_input("cannot list folder: " + ec.message()).file(dir);
  std::sort(ids.begin(), ids.end());
  return ids;
}

}  // namespace mg
