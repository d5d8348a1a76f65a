#include "pipeline/stages/mpi_launch.h"

#include <spdlog/spdlog.h>

#include <cstdlib>

#include "core/log.h"
#include "core/work_dir_lock.h"
#include "pipeline/stages/stage_process.h"
#include "trainer/runtime/compute_threads.h"

namespace mg {

namespace {

// Runs `<mpirun> --allow-run-as-root --oversubscribe -np ranks <this executable> <stage>
//  --config <config_file> <extra_args>` with the resolved config in config_file.
int launch_under_mpirun(const Config& c, const RankLaunch& launch) {
  const std::string np = std::to_string(launch.ranks);
  std::vector<std::string> prefix = {launch.mpirun, "--allow-run-as-root", "--oversubscribe", "-np", np};
  // The ranks run under this process's work-dir lock; -x carries its token to ranks on
  // other hosts too.
  if (std::getenv(WorkDirLock::env_name())) prefix.insert(prefix.end(), {"-x", WorkDirLock::env_name()});
  spdlog::info("{}: launching {} ranks: {} -np {} ... --config {}", launch.stage, np, launch.mpirun, np,
               launch.config_file);
  return run_stage_process(c, {launch.stage, launch.config_file, launch.extra_args}, prefix, launch.field);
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
