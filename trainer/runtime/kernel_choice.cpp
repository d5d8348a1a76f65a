#include "trainer/runtime/kernel_choice.h"

#include <ATen/Parallel.h>
#include <spdlog/spdlog.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"

namespace mg {
namespace {

std::mutex& choices_mutex() {
  static std::mutex m;
  return m;
}

std::map<std::string, bool>& choices() {
  static std::map<std::string, bool> c;
  return c;
}

// The cache's contents ({} when absent; logged and {} when unreadable or not an object).
Json read_cache(const std::string& path) {
  if (path.empty() || !std::filesystem::exists(path)) return Json::object();
  try {
    Json j = Json::parse(read_file(path));
    if (j.is_object()) return j;
    spdlog::warn("{}: not a JSON object; the kernel choices are measured again and the file rewritten", path);
  } catch (const Error& e) {
    spdlog::warn("{}: {}; the kernel choices are measured again and the file rewritten", path, e.what());
  }
  return Json::object();
}

// The cached verdict of `op` on `cpu`: 1 fast, 0 portable, -1 none.
int cached_verdict(const Json& cache, const std::string& cpu, const std::string& op) {
  if (!cache.contains(cpu) || !cache.at(cpu).is_object() || !cache.at(cpu).contains(op)) return -1;
  const Json& e = cache.at(cpu).at(op);
  if (!e.is_object() || !e.contains("fast") || !e.at("fast").is_bool()) return -1;
  return e.at("fast").as_bool() ? 1 : 0;
}

// Adds the verdict to `cache` (read under the file lock, so no other process wrote since)
// and writes it to `path`.
void write_cache(const std::string& path, Json cache, const std::string& cpu, const std::string& op,
                 const KernelTimes& t, bool fast) {
  if (path.empty()) return;
  try {
    if (!cache.contains(cpu) || !cache.at(cpu).is_object()) cache[cpu] = Json::object();
    Json& entry = cache[cpu][op];
    entry["fast"] = fast;
    entry["portable_s"] = t.portable_s;
    entry["fast_s"] = t.fast_s;
    write_file_atomically(path, cache.dump(2) + "\n");
  } catch (const Error& e) {  // a read-only home: the verdict holds for this process
    spdlog::warn("kernel choice of {} not cached: {}", op, e.what());
  }
}

// An exclusive flock on `<cache>.lock` for the scope, so that processes that start together
// (the ranks of one job, tests run in parallel) measure once and agree: a verdict drawn
// twice could differ under load, and the two paths round differently. No lock (a cache
// folder that cannot be made) leaves each process to its own measurement.
class CacheLock {
 public:
  explicit CacheLock(const std::string& cache) {
    if (cache.empty()) return;
    try {
      make_dirs(std::filesystem::path(cache).parent_path().string());
    } catch (const Error&) {
      return;
    }
    fd_ = ::open((cache + ".lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ >= 0 && ::flock(fd_, LOCK_EX) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~CacheLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock
  }
  CacheLock(const CacheLock&) = delete;
  CacheLock& operator=(const CacheLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace

std::string cpu_model_name() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos)
      return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

std::string kernel_cache_path() {
  if (const char* p = std::getenv("MOTIONGPT_KERNEL_CACHE"); p && *p) return p;
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return std::string(x) + "/motiongpt/kernels.json";
  if (const char* h = std::getenv("HOME"); h && *h) return std::string(h) + "/.cache/motiongpt/kernels.json";
  return "";
}

std::string kernel_choice_basis() {
  if (const char* force = std::getenv("MOTIONGPT_KERNELS"); force && *force && std::string(force) != "auto")
    return std::string("MOTIONGPT_KERNELS=") + force;
  const std::string cache = kernel_cache_path();
  return "the per-CPU kernel choice for " + cpu_model_name() + (cache.empty() ? ", not cached" : ", cache " + cache);
}

std::string kernel_choice_key(const std::string& op) {
  return op + "@" + std::to_string(at::get_num_threads()) + "t";
}

bool use_fast_kernel(const std::string& op, const std::function<KernelTimes()>& measure) {
  if (const char* force = std::getenv("MOTIONGPT_KERNELS"); force && *force) {
    const std::string f = force;
    if (f == "fast") return true;
    if (f == "portable") return false;
    if (f != "auto")
      throw bad_input("MOTIONGPT_KERNELS is '" + f + "'").field("MOTIONGPT_KERNELS").hint("auto | portable | fast");
  }
  // A path's gain depends on the threads it runs on (Winograd's extra passes pay on 2
  // threads and cost on 1 on the same CPU), so the verdict is per thread count.
  const std::string key = kernel_choice_key(op);
  std::lock_guard<std::mutex> lock(choices_mutex());
  if (auto it = choices().find(key); it != choices().end()) return it->second;
  const std::string cpu = cpu_model_name(), path = kernel_cache_path();
  const CacheLock file_lock(path);
  const Json cache = read_cache(path);
  const int cached = cached_verdict(cache, cpu, key);
  bool fast;
  if (cached >= 0) {
    fast = cached == 1;
  } else {
    const KernelTimes t = measure();
    fast = t.fast_s < kFastKernelMargin * t.portable_s;
    spdlog::info("kernel choice on {}: {} takes its {} path ({:.3g} ms portable, {:.3g} ms fast){}", cpu, key,
                fast ? "fast" : "portable", 1e3 * t.portable_s, 1e3 * t.fast_s, path.empty() ? "" : ", cached in " + path);
    write_cache(path, cache, cpu, key, t, fast);
  }
  choices()[key] = fast;
  return fast;
}

void reset_kernel_choices() {
  std::lock_guard<std::mutex> lock(choices_mutex());
  choices().clear();
}

}  // namespace mg
