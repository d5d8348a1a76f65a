#pragma once
// Checkpoint directories (docs/formats.md#checkpoints):
//   <root>/step-000100/{...files..., MANIFEST.json}   MANIFEST: file -> {bytes, sha256}
//   <root>/LATEST                                     name of the newest complete one
// save() writes into `step-000100.partial/`, fsyncs every file, writes MANIFEST.json,
// renames the directory, then replaces LATEST by write-temp + rename, then prunes to
// keep_last. A crash at any point leaves the previous checkpoint intact and valid.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace mg {

// One writer per root (rank 0 in training); not thread-safe. A checkpoint
// saved twice for the same step replaces the earlier one (atomically where the
// filesystem supports renameat2(RENAME_EXCHANGE), else by rename-aside).
class CheckpointStore {
 public:
  // keep_last <= 0 keeps every checkpoint.
  CheckpointStore(std::string root, int keep_last);

  // `write_files(dir)` creates the checkpoint's files inside `dir` (plain writes; the
  // store does the fsync/manifest/rename). Returns the final directory path.
  std::string save(int64_t step, const std::function<void(const std::string& dir)>& write_files);

  // The newest checkpoint whose manifest verifies (LATEST first, then by step
  // descending); damaged ones are skipped with a warning naming the reason.
  // nullopt when none is valid.
  std::optional<std::string> latest_valid() const;
  // Verifies one checkpoint directory; returns "" if valid, else the reason.
  static std::string verify(const std::string& dir);
  // Complete checkpoint directories, oldest first.
  std::vector<std::string> list() const;
  // Step number from a directory name "step-000100" (-1 if not one).
  static int64_t step_of(const std::string& dir);
  // Directory name of a step: "step-000100" (at least 6 digits).
  static std::string dir_name(int64_t step);
  // Name of the manifest inside every checkpoint directory.
  static constexpr const char* kManifest = "MANIFEST.json";

  const std::string& root() const { return root_; }

 private:
  // Deletes leftover .partial/.stale directories and all but the newest keep_last
  // checkpoints; `just_saved` (known valid) is never deleted.
  void prune(const std::string& just_saved) const;
  std::string root_;
  int keep_last_;
};

}  // namespace mg
