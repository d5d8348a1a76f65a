#include "core/file_digest_cache.h"

#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"
#include "core/sha256.h"
#include "core/utf8.h"

namespace mg {
namespace {

constexpr const char* kFormat = "motiongpt.hash-cache";
constexpr int64_t kVersion = 1;

int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string key_of(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(path, ec);
  return (ec ? std::filesystem::path(path) : abs).lexically_normal().string();
}

std::string state_text(const FileState& s) {
  return std::to_string(s.size) + " " + std::to_string(s.mtime_ns) + " " + std::to_string(s.ctime_ns) +
         " " + std::to_string(s.inode) + " " + std::to_string(s.device);
}

bool parse_state(const std::string& text, FileState& s) {
  long long size, mtime, ctime;
  unsigned long long inode, device;
  char extra;
  if (std::sscanf(text.c_str(), "%lld %lld %lld %llu %llu %c", &size, &mtime, &ctime, &inode, &device,
                  &extra) != 5)
    return false;
  s = FileState{size, mtime, ctime, inode, device};
  return true;
}

}  // namespace

bool FileState::operator==(const FileState& o) const {
  return size == o.size && mtime_ns == o.mtime_ns && ctime_ns == o.ctime_ns && inode == o.inode &&
         device == o.device;
}

bool stat_file(const std::string& path, FileState& out) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return false;
  out.size = int64_t(st.st_size);
  out.mtime_ns = int64_t(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  out.ctime_ns = int64_t(st.st_ctim.tv_sec) * 1000000000 + st.st_ctim.tv_nsec;
  out.inode = uint64_t(st.st_ino);
  out.device = uint64_t(st.st_dev);
  return true;
}

FileDigestCache& FileDigestCache::process() {
  static FileDigestCache cache;
  return cache;
}

int64_t FileDigestCache::racy_window_ns(const FileState& s) {
  return s.mtime_ns % 1000000000 == 0 ? 2000000000 : 100000000;
}

bool FileDigestCache::trusted(const Entry& e, const FileState& now) const {
  return e.state == now && now.mtime_ns + racy_window_ns(now) <= e.hashed_at_ns;
}

std::string FileDigestCache::sha256(const std::string& path) {
  const std::string key = key_of(path);
  FileState before;
  if (!stat_file(path, before)) return sha256_file(path);  // throws, naming the file
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = entries_.find(key);
    if (it != entries_.end() && trusted(it->second, before)) return it->second.sha256;
  }
  const int64_t hashed_at = now_ns();
  std::string digest = sha256_file(path);
  FileState after;
  std::lock_guard<std::mutex> lock(mu_);
  ++files_hashed_;
  // A file that changed while it was read gives a digest of no particular state.
  if (stat_file(path, after) && after == before) {
    entries_[key] = Entry{before, hashed_at, digest};
    dirty_ = true;
  }
  return digest;
}

void FileDigestCache::persist_in(const std::string& cache_file) {
  std::lock_guard<std::mutex> lock(mu_);
  cache_file_ = cache_file;
  std::error_code ec;
  if (cache_file.empty() || !std::filesystem::exists(cache_file, ec)) return;
  std::map<std::string, Entry> loaded;
  try {
    const Json doc = Json::parse(read_file(cache_file), cache_file);
    if (doc.at("format").as_string("format") != kFormat || doc.at("version").as_int("version") != kVersion)
      throw bad_input("not a version " + std::to_string(kVersion) + " hash cache");
    for (const auto& [path, v] : doc.at("files").as_object("files")) {
      Entry e;
      if (!parse_state(v.at("state").as_string("state"), e.state))
        throw bad_input("bad state of " + path);
      e.hashed_at_ns = v.at("hashed_at_ns").as_int("hashed_at_ns");
      e.sha256 = v.at("sha256").as_string("sha256");
      if (e.sha256.size() != 64) throw bad_input("bad sha256 of " + path);
      loaded[path] = std::move(e);
    }
  } catch (const Error& e) {
    spdlog::warn("{}: ignoring the hash cache ({}); inputs are hashed afresh", cache_file, e.what());
    dirty_ = true;  // replace it with a sound one on the next save
    return;
  }
  for (auto& [k, e] : entries_) loaded[k] = e;  // what this process hashed wins
  entries_ = std::move(loaded);
}

void FileDigestCache::save() {
  std::lock_guard<std::mutex> lock(mu_);
  if (cache_file_.empty() || !dirty_) return;
  Json files = Json::object();
  for (const auto& [path, e] : entries_) {
    FileState now;
    if (!is_valid_utf8(path) || !stat_file(path, now) || now != e.state) continue;
    Json v = Json::object();
    v["state"] = state_text(e.state);
    v["hashed_at_ns"] = e.hashed_at_ns;
    v["sha256"] = e.sha256;
    files[path] = v;
  }
  Json doc = Json::object();
  doc["format"] = kFormat;
  doc["version"] = kVersion;
  doc["files"] = files;
  try {
    write_file_atomically(cache_file_, doc.dump(1) + "\n");
    dirty_ = false;
  } catch (const Error& e) {
    spdlog::warn("cannot save the hash cache: {}", e.what());
  }
}

void FileDigestCache::reset() {
  std::lock_guard<std::mutex> lock(mu_);
  entries_.clear();
  cache_file_.clear();
  dirty_ = false;
  files_hashed_ = 0;
}

int64_t FileDigestCache::files_hashed() const {
  std::lock_guard<std::mutex> lock(mu_);
  return files_hashed_;
}

std::string cached_sha256_file(const std::string& path) { return FileDigestCache::process().sha256(path); }

}  // namespace mg
