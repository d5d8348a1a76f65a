#pragma once
// Atomic outputs: a stage's output is complete or absent. Write to a temporary sibling
// `<path>.<host>-<pid>-<n>.partial` (unique per writer, so two writers of one file never
// share it), fsync, rename over `<path>`, fsync the directory (LevelDB's CURRENT
// discipline). Every failure of the file system is an io_error naming `path` (exit 2).
#include <functional>
#include <string>

namespace mg {

// A fresh name for the temporary sibling of `path`: every call gives another one.
std::string partial_path(const std::string& path);

// Removes the temporary siblings of `path` that writers on this host left when they
// died (their process is gone); those of live writers and of other hosts stay.
void remove_stale_partials(const std::string& path);

// Calls `write(tmp_path)` to produce the file at tmp_path, then fsyncs and renames it to
// `path`. If `write` throws, the partial file is removed and the exception propagates
// (an mg::Error that names tmp_path names `path` instead); an existing file at `path` is
// left untouched.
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
