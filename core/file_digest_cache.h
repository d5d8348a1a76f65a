#pragma once
// The sha256 of input files, computed at most once per process and remembered across
// runs, so that a `pipeline run` with nothing to do reads no data (motions.h5 is several
// GB at HumanML3D scale and every later stage names it as an input).
//
// A digest is reused while the file's state is what it was when it was hashed: the same
// path, size, modification and status-change times (ns), inode and device. Replacing a
// file (rename), rewriting it or touching it changes that state, so it is hashed again.
// One blind spot is guarded: a file modified within the same timestamp tick as an earlier
// write keeps its mtime, so an entry is trusted only when the file was last changed
// clearly before it was hashed (racy_window_ns); a fresher file is hashed again.
//
// Persistence (persist_in/save) is for the one process that owns the work dir (it holds
// the work-dir lock); every other process keeps its cache in memory. The cache file is a
// hint, never the truth: an absent, damaged or foreign one is an empty cache.
// Thread-safe.
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace mg {

// What stat(2) reports about a file, in the terms the cache compares.
struct FileState {
  int64_t size = 0, mtime_ns = 0, ctime_ns = 0;
  uint64_t inode = 0, device = 0;
  bool operator==(const FileState& o) const;
  bool operator!=(const FileState& o) const { return !(*this == o); }
};
// False when `path` cannot be stat'ed.
bool stat_file(const std::string& path, FileState& out);

class FileDigestCache {
 public:
  // The cache every caller in this process shares.
  static FileDigestCache& process();

  // The sha256 of the regular file at `path`: the remembered digest while the file's
  // state matches, else read and hashed now. Throws mg::Error (BadInput) naming the
  // file when it cannot be read.
  std::string sha256(const std::string& path);

  // Remembers digests in `cache_file` across runs: loads the entries it holds now (a
  // damaged file is ignored with a warning) and makes save() write there. An empty name
  // stops persisting; the entries stay in memory.
  void persist_in(const std::string& cache_file);
  // Writes the entries whose files still have the recorded state to the persist_in
  // file, atomically, when something changed since the last load or save. A failure
  // to write is a warning: the cache only saves time.
  void save();
  // Forgets every entry and the cache file (tests, and a process that gives the work
  // dir up).
  void reset();

  // Files read and hashed by this process so far (tests and benchmarks check reuse).
  int64_t files_hashed() const;

  // How long after a file's last change its digest may be trusted: 2 s on a file system
  // with whole-second timestamps (FAT, HFS+, ext3), 100 ms where they are finer.
  static int64_t racy_window_ns(const FileState& s);

 private:
  struct Entry {
    FileState state;
    int64_t hashed_at_ns = 0;
    std::string sha256;
  };
  bool trusted(const Entry& e, const FileState& now) const;

  mutable std::mutex mu_;
  std::map<std::string, Entry> entries_;  // by absolute, normalised path
  std::string cache_file_;
  bool dirty_ = false;
  int64_t files_hashed_ = 0;
};

// FileDigestCache::process().sha256(path): the hash of a stage input.
std::string cached_sha256_file(const std::string& path);

}  // namespace mg
