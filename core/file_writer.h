#pragma once
// A file written with plain POSIX calls, so that every failure carries the system's
// reason: each one is an io_error naming the file (BadInput, exit 2: a full disk is the
// user's to fix, in every stage alike).
#include <cstddef>
#include <string>

namespace mg {

class FileWriter {
 public:
  enum class Mode { Truncate, Append };
  // Creates (or truncates, or opens for appending) `path`, mode 0644.
  explicit FileWriter(const std::string& path, Mode mode = Mode::Truncate);
  // Closes without reporting: call close() on the path that succeeds.
  ~FileWriter();
  FileWriter(const FileWriter&) = delete;
  FileWriter& operator=(const FileWriter&) = delete;

  // All `n` bytes, retrying short writes and EINTR.
  void write(const void* data, size_t n);
  void write(const std::string& s) { write(s.data(), s.size()); }
  void sync();   // fsync
  void close();  // checked; afterwards the object may only be destroyed

  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
};

}  // namespace mg
