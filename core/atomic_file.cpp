#include "core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace mg {
namespace fs = std::filesystem;

std::string partial_path(const std::string& path) { return path + ".partial"; }

void fsync_path(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY);
  if (fd < 0) throw internal_error(std::string("cannot open for fsync: ") + std::strerror(errno)).file(path);
  int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0) throw internal_error(std::string("fsync failed: ") + std::strerror(errno)).file(path);
}

void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write) {
  const std::string tmp = partial_path(path);
  fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) make_dirs(parent.string());
  std::error_code ec;
  fs::remove_all(tmp, ec);
  try {
    write(tmp);
    fsync_path(tmp);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::string why = std::strerror(errno);
    fs::remove_all(tmp, ec);
    throw internal_error("cannot rename " + tmp + " into place: " + why).file(path);
  }
  fsync_path(parent.empty() ? "." : parent.string());
}

void write_file_atomically(const std::string& path, const std::string& content) {
  write_atomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) throw internal_error("write failed").file(tmp);
  });
}

std::string read_file(const std::string& path) {
  std::error_code ec;
  // An ifstream opens a directory and reads it as empty: say what it is instead.
  if (fs::is_directory(path, ec)) throw bad_input("is a directory, expected a file").file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw bad_input("cannot open file").file(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw bad_input("read error").file(path);
  return ss.str();
}

void make_dirs(const std::string& path) {
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) throw bad_input("cannot create directory: " + ec.message()).file(path);
}

}  // namespace mg
