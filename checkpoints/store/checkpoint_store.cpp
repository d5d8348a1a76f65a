// Checkpoint directories (checkpoint_store.h): the save protocol, retention and the
// resume lookup. The commit point of a save is the rename of step-N.partial/ to
// step-N/; LATEST is a hint replaced afterwards, so a crash anywhere leaves either
// the old or the new checkpoint complete, never a half-written one that looks whole.
#include "checkpoints/store/checkpoint_store.h"

#include <algorithm>
#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <spdlog/spdlog.h>

#include "checkpoints/store/install_dir.h"
#include "checkpoints/store/manifest.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/strings.h"

namespace mg {
namespace fs = std::filesystem;
namespace {

constexpr const char* kLatest = "LATEST";
constexpr const char* kPartialSuffix = ".partial";

}  // namespace

CheckpointStore::CheckpointStore(std::string root, int keep_last)
    : root_(std::move(root)), keep_last_(keep_last) {}

std::string CheckpointStore::dir_name(int64_t step) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "step-%06" PRId64, step);
  return buf;
}

int64_t CheckpointStore::step_of(const std::string& dir) {
  fs::path p(dir);
  std::string name = p.filename().string();
  if (name.empty()) name = p.parent_path().filename().string();  // "…/step-000100/"
  if (name.size() <= 5 || name.compare(0, 5, "step-") != 0) return -1;
  int64_t v = 0;
  for (size_t i = 5; i < name.size(); ++i) {
    char c = name[i];
    if (c < '0' || c > '9') return -1;
    if (v > (INT64_MAX - (c - '0')) / 10) return -1;
    v = v * 10 + (c - '0');
  }
  return v;
}

std::string CheckpointStore::save(int64_t step,
                                  const std::function<void(const std::string& dir)>& write_files) {
  if (step < 0) throw internal_error("checkpoint step must be >= 0, got " + std::to_string(step));
  make_dirs(root_);
  const std::string name = dir_name(step);
  const std::string final_dir = root_ + "/" + name;
  const std::string partial = final_dir + kPartialSuffix;
  std::error_code ec;
  fs::remove_all(partial, ec);
  make_dirs(partial);
  try {
    write_files(partial);
    write_checkpoint_manifest(partial, step);
  } catch (...) {
    fs::remove_all(partial, ec);
    throw;
  }
  install_checkpoint_dir(partial, final_dir, root_);
  write_file_atomically(root_ + "/" + kLatest, name + "\n");
  prune(final_dir);
  return final_dir;
}

std::vector<std::string> CheckpointStore::list() const {
  std::vector<std::pair<int64_t, std::string>> found;
  std::error_code ec;
  if (!fs::is_directory(root_, ec)) return {};
  for (const auto& entry : fs::directory_iterator(root_, ec)) {
    const std::string name = entry.path().filename().string();
    if (step_of(name) >= 0 && entry.is_directory(ec)) found.emplace_back(step_of(name), name);
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> out;
  for (const auto& f : found) out.push_back(root_ + "/" + f.second);
  return out;
}

std::optional<std::string> CheckpointStore::latest_valid() const {
  std::string tried;
  const std::string latest_path = root_ + "/" + kLatest;
  std::error_code ec;
  if (fs::exists(latest_path, ec)) {
    std::string name;
    try {
      name = trim(read_file(latest_path));
    } catch (const Error& e) {
      spdlog::warn("{}", e.what());
    }
    if (step_of(name) < 0 || name.find('/') != std::string::npos) {
      spdlog::warn("{}: \"{}\" is not a checkpoint name; ignoring it", latest_path, name);
    } else {
      tried = root_ + "/" + name;
      std::string reason = fs::is_directory(tried, ec) ? verify(tried) : "it is missing";
      if (reason.empty()) return tried;
      spdlog::warn("{} names {}, but {}; looking for an older checkpoint", latest_path, name, reason);
    }
  }
  std::vector<std::string> dirs = list();
  for (auto it = dirs.rbegin(); it != dirs.rend(); ++it) {
    if (*it == tried) continue;
    std::string reason = verify(*it);
    if (reason.empty()) {
      if (!tried.empty()) spdlog::warn("falling back to checkpoint {}", *it);
      return *it;
    }
    spdlog::warn("skipping damaged checkpoint {}: {}", *it, reason);
  }
  return std::nullopt;
}

void CheckpointStore::prune(const std::string& just_saved) const {
  std::error_code ec;
  std::vector<fs::path> leftovers;  // left by crashed saves
  for (const auto& entry : fs::directory_iterator(root_, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.compare(0, 5, "step-") == 0 &&
        (has_suffix(name, kPartialSuffix) || has_suffix(name, kStaleSuffix)))
      leftovers.push_back(entry.path());
  }
  for (const fs::path& p : leftovers) fs::remove_all(p, ec);
  if (keep_last_ <= 0) return;
  std::vector<std::string> dirs = list();
  const size_t n = dirs.size(), keep = size_t(keep_last_);
  for (size_t i = 0; i + keep < n; ++i) {
    if (dirs[i] == just_saved) continue;
    // Renamed aside first, so a crash mid-deletion leaves no half-deleted directory
    // under a checkpoint name (only a .stale leftover, removed by the next prune).
    spdlog::info("removing old checkpoint {}", dirs[i]);
    const std::string stale = dirs[i] + kStaleSuffix;
    fs::remove_all(stale, ec);
    if (std::rename(dirs[i].c_str(), stale.c_str()) != 0) {
      spdlog::warn("cannot remove {}: {}", dirs[i], std::strerror(errno));
      continue;
    }
    fs::remove_all(stale, ec);
    if (ec) spdlog::warn("cannot remove {}: {}", stale, ec.message());
  }
}

}  // namespace mg
