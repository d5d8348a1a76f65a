#pragma once
// Telling a missing per-clip file from one that is there but cannot be read. The
// HumanML3D loaders skip ids whose file is absent (docs/motion-representation.md#dataset-layout),
// so a missing file is a counted warning; an entry that exists but is not a readable regular file
// (a directory named x.npy, a dangling symlink, no read permission) is a fatal error, since
// it means the dataset is damaged rather than smaller.
#include <string>
#include <vector>

namespace mg {

enum class FilePresence { Missing, Regular, Unreadable };

struct FileProbe {
  FilePresence state = FilePresence::Missing;
  std::string reason;  // for Unreadable: "is a directory", "dangling symlink", ...
};

FileProbe probe_file(const std::string& path);

// Throws mg::Error (BadInput) naming `path` unless it is a readable regular file.
void require_readable_file(const std::string& path);

// Names in `dir` ending in `ext` (e.g. ".npy"), without the extension, sorted. Entries
// that are not readable regular files are fatal (as above). Throws for a missing folder.
std::vector<std::string> list_ids_with_extension(const std::string& dir, const std::string& ext);

}  // namespace mg
