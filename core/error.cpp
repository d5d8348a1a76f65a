#include "core/error.h"

#include <cerrno>
#include <cstring>

namespace mg {

Error::Error(ErrorKind kind, std::string message)
    : std::runtime_error(message), kind_(kind), message_(std::move(message)) {
  rebuild();
}

Error& Error::file(const std::string& path) { file_ = path; rebuild(); return *this; }
Error& Error::field(const std::string& name) { field_ = name; rebuild(); return *this; }
Error& Error::row(int64_t index) { row_ = index; rebuild(); return *this; }
Error& Error::hint(const std::string& text) { hint_ = text; rebuild(); return *this; }

const char* Error::what() const noexcept { return full_.c_str(); }

void Error::rebuild() {
  full_.clear();
  if (!file_.empty()) full_ += file_ + ": ";
  if (!field_.empty()) full_ += field_ + ": ";
  if (row_) full_ += "row " + std::to_string(*row_) + ": ";
  full_ += message_;
  if (!hint_.empty()) full_ += " (hint: " + hint_ + ")";
}

Error bad_input(const std::string& message) { return Error(ErrorKind::BadInput, message); }
Error internal_error(const std::string& message) { return Error(ErrorKind::Internal, message); }

Error io_error(const std::string& action, const std::string& path, int err) {
  Error e = bad_input(action + ": " + std::strerror(err));
  e.file(path);
  if (err == ENOSPC || err == EDQUOT || err == EFBIG)
    e.hint("free space on that disk (or raise the quota or file-size limit) and run the command again");
  else if (err == EACCES || err == EPERM || err == EROFS)
    e.hint("check the permissions of the file and its folder, and that the disk is not read-only");
  return e;
}

}  // namespace mg
