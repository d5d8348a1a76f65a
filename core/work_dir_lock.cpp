#include "core/work_dir_lock.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <random>
#include <set>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"

namespace mg {
namespace {

std::mutex g_mu;
std::set<std::string> g_taken;  // lock files this process holds

// What the lock file says about its holder; empty fields when it says nothing readable.
struct Holder {
  int64_t pid = 0;
  std::string host, started, command, token;
};

Holder parse_holder(const std::string& text) {
  Holder h;
  try {
    const Json j = Json::parse(text, "lock");
    h.pid = j.at("pid").as_int();
    h.host = j.at("host").as_string();
    h.started = j.at("started").as_string();
    h.command = j.at("command").as_string();
    h.token = j.at("token").as_string();
  } catch (const Error&) {
    return Holder{};
  }
  return h;
}

Holder read_holder(const std::string& path) {
  try {
    return parse_holder(read_file(path));
  } catch (const Error&) {
    return Holder{};
  }
}

std::string describe(const Holder& h) {
  if (h.token.empty()) return "another process (its lock file is empty or being written)";
  return "pid " + std::to_string(h.pid) + " on host " + h.host + " (`" + h.command + "`, started " +
         h.started + ")";
}

std::string host_name() {
  char buf[256] = "";
  if (::gethostname(buf, sizeof buf - 1) != 0 || !*buf) return "unknown";
  return buf;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string new_token(const std::string& host) {
  std::random_device rd;
  char nonce[17];
  std::snprintf(nonce, sizeof nonce, "%08x%08x", rd(), rd());
  return host + ":" + std::to_string(::getpid()) + ":" + nonce;
}

// The whole content of an open file.
std::string read_fd(int fd) {
  std::string out;
  char buf[4096];
  for (off_t at = 0;;) {
    const ssize_t n = ::pread(fd, buf, sizeof buf, at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return out;
    out.append(buf, size_t(n));
    at += n;
  }
}

// True when `fd` is still the file at `path` (a releasing holder removes it: a lock
// on the removed file would lock nothing).
bool still_at(int fd, const std::string& path) {
  struct stat a {}, b {};
  return ::fstat(fd, &a) == 0 && ::stat(path.c_str(), &b) == 0 && a.st_ino == b.st_ino && a.st_dev == b.st_dev;
}

}  // namespace

WorkDirLock::WorkDirLock(const std::string& dir, const std::string& command) {
  make_dirs(dir);
  path_ = std::filesystem::absolute(std::filesystem::path(dir) / ".motiongpt.lock").lexically_normal().string();
  std::lock_guard<std::mutex> guard(g_mu);
  if (g_taken.count(path_)) return;  // an outer WorkDirLock of this process holds it
  const char* inherited = std::getenv(env_name());
  if (inherited && *inherited && read_holder(path_).token == inherited) {
    spdlog::debug("{}: running under the lock of the process that launched this one", path_);
    return;
  }
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw io_error("cannot open the work-dir lock", path_, errno);
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      ::close(fd);
      if (err == EWOULDBLOCK)
        throw bad_input("the work dir is in use by " + describe(read_holder(path_)))
            .file(dir)
            .hint("wait until that run ends, or give this one another run.work_dir: two runs in one work "
                  "dir would overwrite each other's files");
      throw io_error("cannot lock the work dir", path_, err)
          .hint("run.work_dir must be on a file system with flock(2) (a local disk, NFSv4, Lustre with -o flock)");
    }
    if (!still_at(fd, path_)) {  // released and removed meanwhile: lock the new file
      ::close(fd);
      continue;
    }
    const Holder left = parse_holder(read_fd(fd));
    if (!left.token.empty())
      spdlog::warn("{}: taking over the lock left by {}, which ended without releasing it", path_, describe(left));
    const std::string host = host_name(), token = new_token(host);
    Json j = Json::object();
    j["pid"] = int64_t(::getpid());
    j["host"] = host;
    j["started"] = utc_now();
    j["command"] = command;
    j["token"] = token;
    const std::string text = j.dump() + "\n";
    if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, text.data(), text.size(), 0) != ssize_t(text.size())) {
      const int err = errno;
      ::unlink(path_.c_str());
      ::close(fd);
      throw io_error("cannot write the work-dir lock", path_, err);
    }
    fd_ = fd;
    g_taken.insert(path_);
    ::setenv(env_name(), token.c_str(), 1);  // children launched for this run join it
    return;
  }
  throw internal_error("the work-dir lock keeps being replaced").file(path_);
}

WorkDirLock::~WorkDirLock() {
  if (fd_ < 0) return;
  std::lock_guard<std::mutex> guard(g_mu);
  ::unlink(path_.c_str());  // before the unlock: a waiter that locks the old file retries
  ::close(fd_);
  g_taken.erase(path_);
  ::unsetenv(env_name());
}

}  // namespace mg
