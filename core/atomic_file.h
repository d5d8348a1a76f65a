#pragma once
// Atomic outputs: a stage's output is complete or absent. Write to `<path>.partial`,
// fsync, rename over `<path>`, fsync the directory (LevelDB's CURRENT discipline).
#include <functional>
#include <string>

namespace mg {

// Path of the temporary sibling used while `path` is being written.
std::string partial_path(const std::string& path);

// Calls `write(tmp_path)` to produce the file at tmp_path, then fsyncs and renames it to
// `path`. If `write` throws, the partial file is removed and the exception propagates;
// an existing file at `path` is left untouched.
void write_atomically(const std::string& path,
                      const std::function<void(const std::string& tmp_path)>& write);

// Writes `content` to `path` atomically.
void write_file_atomically(const std::string& path, const std::string& content);

// fsync a file or a directory by path; throws mg::Error on failure.
void fsync_path(const std::string& path);

// Reads a whole file; throws mg::Error (BadInput) naming it when missing, unreadable or
// a directory.
std::string read_file(const std::string& path);

// Creates a directory and its parents (like mkdir -p); throws on failure.
void make_dirs(const std::string& path);

}  // namespace mg
