#pragma once
// One exception type for the whole project. It carries where the problem is (file,
// dataset/field, row) and a hint, so `main` can print one clear line and choose the exit
// code: 2 for bad input or config (the user can fix it), 1 for internal failures.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace mg {

// The exit codes of every command, launch path included (mpirun, `pipeline run`, the
// Slurm scripts); docs/cli.md explains them.
constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;   // a broken invariant of ours: a bug to report
constexpr int kExitBadInput = 2;   // bad input, config or environment (missing file,
                                   // full disk): the message says what to fix
constexpr int kExitStopped = 75;   // stopped by SIGTERM/SIGINT after saving a checkpoint:
                                   // run the same command again to resume (EX_TEMPFAIL)

enum class ErrorKind { BadInput, Internal };

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, std::string message);

  ErrorKind kind() const { return kind_; }
  int exit_code() const { return kind_ == ErrorKind::BadInput ? kExitBadInput : kExitInternal; }

  // Context setters return *this so a throw site reads like a sentence:
  //   throw bad_input("expected 263 columns").file(p).field("/features").row(12);
  Error& file(const std::string& path);
  Error& field(const std::string& name);
  Error& row(int64_t index);
  Error& hint(const std::string& text);

  const std::string& message() const { return message_; }
  const std::string& file_path() const { return file_; }
  const std::string& field_name() const { return field_; }
  // "FILE: FIELD: row N: MESSAGE (hint: ...)"; what() returns the same text.
  const char* what() const noexcept override;

 private:
  void rebuild();
  ErrorKind kind_;
  std::string message_, file_, field_, hint_;
  std::optional<int64_t> row_;
  std::string full_;
};

// Bad user input or config: exit code 2.
Error bad_input(const std::string& message);
// A system call on `path` failed with errno `err` (open, read, write, fsync, rename):
// a full disk, a quota, a file-size limit, a missing permission, a read-only or failing
// device. That is the user's environment, not our bug: BadInput (exit code 2) in every
// stage, the message naming the file and the system's reason, with a hint for the
// out-of-space cases (ENOSPC, EDQUOT, EFBIG). `action` says what failed ("write").
Error io_error(const std::string& action, const std::string& path, int err);
// A broken invariant of our own: exit code 1.
Error internal_error(const std::string& message);

}  // namespace mg
