#pragma once
// Shared test helpers: where the fixtures and the CLI are, scratch directories, and
// running a command (the CLI, mpirun, or a python3 oracle) with its output captured.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

namespace mg::test {

// The message of the mg::Error for bad input (exit code 2) that `f` throws; a test
// failure when it throws none.
std::string error_of(const std::function<void()>& f);

// How often `what` occurs in `text` (overlapping occurrences counted).
size_t count_of(const std::string& text, const std::string& what);

// Sets an environment variable for the scope, restoring the previous value after.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old, had_ = true;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (had_) ::setenv(name_, old_.c_str(), 1);
    else ::unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::string old_;
  bool had_ = false;
};

// Folder of ../shared/fixtures (env MOTIONGPT_FIXTURES overrides); empty if absent.
std::string fixtures_dir();
// fixtures_dir() + "/" + rel; calls GTEST_SKIP-compatible check through the macro below.
std::string fixture(const std::string& rel);
// Repository root (for configs/ and tests/ data).
std::string source_dir();
// Path to the built `motiongpt` executable.
std::string motiongpt_bin();

// A fresh empty directory under the build tree's temp area, removed at destruction
// unless MOTIONGPT_KEEP_TMP is set.
class TempDir {
 public:
  explicit TempDir(const std::string& tag = "t");
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& rel) const { return path_ + "/" + rel; }

 private:
  std::string path_;
};

// The temporary siblings of `path` that atomic writers left behind
// (`<name>.<host>-<pid>-<n>.partial`, see core/atomic_file.h); empty when none.
std::vector<std::string> partial_leftovers(const std::string& path);

struct CommandResult {
  int exit_code = -1;     // the process's exit status, or 128+signal
  std::string output;     // stdout and stderr together
};
// Runs `cmd` through /bin/sh with stderr merged into stdout.
CommandResult run_command(const std::string& cmd);
// run_command with the file-size limit (RLIMIT_FSIZE, soft) at `max_file_bytes` and
// SIGXFSZ ignored: a write past the limit fails with EFBIG, which stands in for a full
// disk without root or a dedicated file system.
CommandResult run_command_with_file_limit(const std::string& cmd, int64_t max_file_bytes);
// The oracle interpreter: Debian's /usr/bin/python3 (where python3-numpy, -h5py, -torch,
// -scipy are installed), not whatever `python3` is first on PATH; MOTIONGPT_PYTHON
// overrides.
std::string python_exe();
// Runs python_exe() on <code> (code is passed through a temporary file) and returns it.
CommandResult run_python(const std::string& code);
// True if python3 can import all the given modules (e.g. "numpy,h5py").
bool python_has(const std::string& modules);
// Opens `report` (a report.html) in headless Chromium with tests/browser/check_report.py
// and its flags `args` (already shell-quoted); exit code 0 when every check passed.
CommandResult check_report_in_browser(const std::string& report, const std::string& args = "");

}  // namespace mg::test

// Skips the current test when the shared fixtures are not available.
#define MG_REQUIRE_FIXTURES()                                                          \
  do {                                                                                 \
    if (::mg::test::fixtures_dir().empty())                                            \
      GTEST_SKIP() << "shared fixtures not found (set MOTIONGPT_FIXTURES)";            \
  } while (0)

#define MG_REQUIRE_PYTHON(mods)                                                        \
  do {                                                                                 \
    if (!::mg::test::python_has(mods)) GTEST_SKIP() << "python3 lacks " << (mods);     \
  } while (0)
