#include "pipeline/stages/mpi_launch.h"

#include <spawn.h>
#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/log.h"
#include "core/work_dir_lock.h"
#include "trainer/runtime/compute_threads.h"

extern char** environ;

namespace mg {

namespace {

pid_t g_child = 0;
// mpirun answers SIGTERM/SIGINT by killing its job a few seconds later, whatever the
// ranks are doing, and then exits 1; SIGUSR2 it forwards to every rank, which treat it
// as their stop request (trainer/training/stop_signal.h): they finish the step or chunk,
// save, exit 75, and mpirun exits 75. A second signal is passed on as it is.
void forward_signal(int sig) {
  static volatile std::sig_atomic_t relayed = 0;
  if (g_child <= 0) return;
  ::kill(g_child, relayed ? sig : SIGUSR2);
  relayed = 1;
}

// Runs `argv` and waits for it, passing SIGTERM/SIGINT on (see forward_signal); returns
// its exit code.
int spawn_and_wait(const std::vector<std::string>& argv, const std::string& field) {
  std::vector<char*> cargv;
  for (const auto& a : argv) cargv.push_back(const_cast<char*>(a.c_str()));
  cargv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawnp(&pid, cargv[0], nullptr, nullptr, cargv.data(), environ) != 0)
    throw bad_input("cannot start '" + argv[0] + "'").field(field)
        .hint("install OpenMPI or set " + field + " to the launcher's path");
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

// Writes the resolved config to launch.config_file and runs
// `<mpirun> --allow-run-as-root --oversubscribe -np ranks <this executable> <stage>
//  --config <config_file> <extra_args>`.
int launch_under_mpirun(const Config& c, const RankLaunch& launch) {
  make_dirs(std::filesystem::path(launch.config_file).parent_path().string());
  write_file_atomically(launch.config_file, dump_config(c));
  const std::string np = std::to_string(launch.ranks);
  std::vector<std::string> argv = {launch.mpirun, "--allow-run-as-root", "--oversubscribe", "-np", np};
  // The ranks run under this process's work-dir lock; -x carries its token to ranks on
  // other hosts too.
  if (std::getenv(WorkDirLock::env_name())) argv.insert(argv.end(), {"-x", WorkDirLock::env_name()});
  argv.insert(argv.end(), {std::filesystem::read_symlink("/proc/self/exe").string(), launch.stage, "--config",
                           launch.config_file});
  argv.insert(argv.end(), launch.extra_args.begin(), launch.extra_args.end());
  spdlog::info("{}: launching {} ranks: {} -np {} ... --config {}", launch.stage, np, launch.mpirun, np,
               launch.config_file);
  return spawn_and_wait(argv, launch.field);
}

}  // namespace

int run_on_ranks(const Config& c, const RankLaunch& launch, const std::function<int(Communicator&)>& body) {
  if (!launched_by_mpi() && launch.ranks > 1) return launch_under_mpirun(c, launch);
  std::unique_ptr<Communicator> comm = make_communicator();
  if (comm->size() > 1) {
    init_logging(comm->rank(), c.run.log_level);
    set_compute_threads(threads_per_process(c.run.threads, comm->local_size()));
  }
  return body(*comm);
}

}  // namespace mg
