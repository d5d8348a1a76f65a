#include "pipeline/stages/stage_process.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <csignal>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"

extern char** environ;

namespace mg {

namespace {

pid_t g_child = 0;
// mpirun answers SIGTERM/SIGINT by killing its job a few seconds later, whatever the
// ranks are doing, and then exits 1; SIGUSR2 it forwards to every rank. A stage started
// directly treats SIGUSR2 as SIGTERM. Either way the stage finishes the step or chunk,
// saves, and exits 75.
void forward_signal(int sig) {
  static volatile std::sig_atomic_t relayed = 0;
  if (g_child <= 0) return;
  ::kill(g_child, relayed ? sig : SIGUSR2);
  relayed = 1;
}

}  // namespace

int run_stage_process(const Config& c, const StageProcess& p, const std::vector<std::string>& prefix,
                      const std::string& field) {
  make_dirs(std::filesystem::path(p.config_file).parent_path().string());
  write_file_atomically(p.config_file, dump_config(c));
  std::vector<std::string> argv = prefix;
  argv.insert(argv.end(), {std::filesystem::read_symlink("/proc/self/exe").string(), p.stage, "--config",
                           p.config_file});
  argv.insert(argv.end(), p.extra_args.begin(), p.extra_args.end());
  std::vector<char*> cargv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, cargv[0], nullptr, nullptr, cargv.data(), environ) != 0) {
    Error e = bad_input("cannot start '" + argv[0] + "'");
    if (!field.empty()) e.field(field).hint("install OpenMPI or set " + field + " to the launcher's path");
    throw e;
  }
  g_child = pid;
  std::signal(SIGTERM, forward_signal);
  std::signal(SIGINT, forward_signal);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::signal(SIGTERM, SIG_DFL);
  std::signal(SIGINT, SIG_DFL);
  g_child = 0;
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

}  // namespace mg
