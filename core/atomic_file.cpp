#include "core/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/file_writer.h"

namespace mg {
namespace fs = std::filesystem;

namespace {

// The host part of temporary names: the short host name, reduced to [A-Za-z0-9_].
const std::string& host_tag() {
  static const std::string tag = [] {
    char buf[256] = "";
    if (::gethostname(buf, sizeof buf - 1) != 0) return std::string("host");
    std::string t;
    for (const char* p = buf; *p && *p != '.'; ++p)
      t += std::isalnum(static_cast<unsigned char>(*p)) ? *p : '_';
    return t.empty() ? std::string("host") : t;
  }();
  return tag;
}

// "<host>-<pid>" of a temporary name "<file>.<host>-<pid>-<n>.partial"; false if the
// name is not one of `file`'s.
bool writer_of(const std::string& name, const std::string& file, std::string& host, long& pid) {
  const std::string suffix = ".partial";
  if (name.size() <= file.size() + 1 + suffix.size() || name.compare(0, file.size() + 1, file + ".") != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return false;
  const std::string mid = name.substr(file.size() + 1, name.size() - file.size() - 1 - suffix.size());
  const size_t counter_dash = mid.rfind('-');
  if (counter_dash == std::string::npos || counter_dash == 0) return false;
  const size_t pid_dash = mid.rfind('-', counter_dash - 1);
  if (pid_dash == std::string::npos) return false;
  host = mid.substr(0, pid_dash);
  const std::string pid_text = mid.substr(pid_dash + 1, counter_dash - pid_dash - 1);
  if (pid_text.empty() || pid_text.find_first_not_of("0123456789") != std::string::npos) return false;
  pid = std::stol(pid_text);
  return true;
}

}  // namespace

std::string partial_path(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  return path + "." + host_tag() + "-" + std::to_string(::getpid()) + "-" + std::to_string(++counter) +
         ".partial";
}

void remove_stale_partials(const std::string& path) {
  const fs::path p(path);
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  const std::string file = p.filename().string();
  std::error_code ec;
  for (auto it = fs::directory_iterator(dir, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    std::string host;
    long pid = 0;
    if (!writer_of(it->path().filename().string(), file, host, pid)) continue;
    if (host != host_tag() || pid == long(::getpid())) continue;
    if (::kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to judge)
    std::error_code rm;
    fs::remove_all(it->path(), rm);
  }
}

void fsync_path(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw io_error("cannot open for fsync", path, errno);
  int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw io_error("fsync failed", path, err);
}

void write_atomically(const std::string& path,
                      const std::function<void(const std::string&)>& write) {
  const std::string tmp = partial_path(path);
  fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) make_dirs(parent.string());
  std::error_code ec;
  try {
    write(tmp);
    fsync_path(tmp);
    if (std::rename(tmp.c_str(), path.c_str()) != 0) throw io_error("cannot rename " + tmp + " into place", path, errno);
  } catch (Error& e) {
    fs::remove_all(tmp, ec);
    if (e.file_path() == tmp) e.file(path);
    throw;
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  fsync_path(parent.empty() ? "." : parent.string());
}

void write_file_atomically(const std::string& path, const std::string& content) {
  write_atomically(path, [&](const std::string& tmp) {
    FileWriter out(tmp);
    out.write(content);
    out.close();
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
