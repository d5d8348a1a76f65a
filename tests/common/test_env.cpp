#include "tests/common/test_env.h"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace mg::test {
namespace fs = std::filesystem;

size_t count_of(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no mg::Error thrown";
  return "";
}

std::string fixtures_dir() {
  const char* env = std::getenv("MOTIONGPT_FIXTURES");
  std::string dir = env && *env ? env : MOTIONGPT_FIXTURES_DEFAULT;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return "";
  return fs::weakly_canonical(dir).string();
}

std::string fixture(const std::string& rel) { return fixtures_dir() + "/" + rel; }

std::string source_dir() { return MOTIONGPT_SOURCE_DIR; }

std::string motiongpt_bin() {
  const char* env = std::getenv("MOTIONGPT_BIN");
  return env && *env ? env : MOTIONGPT_BIN_DEFAULT;
}

TempDir::TempDir(const std::string& tag) {
  static std::atomic<int> counter{0};
  fs::path base = fs::temp_directory_path() / "motiongpt-tests";
  fs::create_directories(base);
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : tag;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.') c = '_';
  path_ = (base / (name + "-" + std::to_string(::getpid()) + "-" +
                   std::to_string(counter++))).string();
  fs::remove_all(path_);
  fs::create_directories(path_);
}

TempDir::~TempDir() {
  if (std::getenv("MOTIONGPT_KEEP_TMP")) return;
  std::error_code ec;
  fs::remove_all(path_, ec);
}

CommandResult run_command(const std::string& cmd) {
  CommandResult r;
  FILE* p = ::popen(("(" + cmd + ") 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  int status = ::pclose(p);
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) r.exit_code = 128 + WTERMSIG(status);
  return r;
}

CommandResult run_command_with_file_limit(const std::string& cmd, int64_t max_file_bytes) {
  CommandResult r;
  int out[2];
  if (::pipe(out) != 0) return r;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(out[1], 1);
    ::dup2(out[1], 2);
    ::close(out[0]);
    ::close(out[1]);
    ::signal(SIGXFSZ, SIG_IGN);  // inherited across exec
    rlimit rl{rlim_t(max_file_bytes), RLIM_INFINITY};
    ::setrlimit(RLIMIT_FSIZE, &rl);
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(out[1]);
  char buf[4096];
  for (ssize_t n; (n = ::read(out[0], buf, sizeof buf)) > 0;) r.output.append(buf, size_t(n));
  ::close(out[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  else if (WIFSIGNALED(status)) r.exit_code = 128 + WTERMSIG(status);
  return r;
}

std::vector<std::string> partial_leftovers(const std::string& path) {
  const fs::path p(path);
  const std::string prefix = p.filename().string() + ".";
  std::vector<std::string> out;
  std::error_code ec;
  for (auto it = fs::directory_iterator(p.parent_path().empty() ? "." : p.parent_path(), ec);
       !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind(prefix, 0) == 0 && name.size() > 8 && name.compare(name.size() - 8, 8, ".partial") == 0)
      out.push_back(it->path().string());
  }
  return out;
}

std::string python_exe() {
  const char* env = std::getenv("MOTIONGPT_PYTHON");
  return env && *env ? env : "/usr/bin/python3";
}

CommandResult run_python(const std::string& code) {
  static std::atomic<int> counter{0};
  fs::path file = fs::temp_directory_path() /
                  ("mg-oracle-" + std::to_string(::getpid()) + "-" +
                   std::to_string(counter++) + ".py");
  { std::ofstream(file) << code; }
  CommandResult r = run_command(python_exe() + " " + file.string());
  fs::remove(file);
  return r;
}

CommandResult check_report_in_browser(const std::string& report, const std::string& args) {
  return run_command(python_exe() + " " + source_dir() + "/tests/browser/check_report.py '" + report + "' " + args);
}

bool python_has(const std::string& modules) {
  return run_command(python_exe() + " -c 'import " + modules + "'").exit_code == 0;
}

}  // namespace mg::test
