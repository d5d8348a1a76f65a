#pragma once
// The prologue every data-parallel stage shares (finetune, evaluator-train, base-lm,
// generate, evaluate). Started without an MPI launcher and with ranks > 1 (e.g. by
// `pipeline run`), a stage re-executes itself under `<mpirun> -np ranks` with the resolved
// config and returns mpirun's exit code; SIGTERM/SIGINT reach the ranks through mpirun as
// SIGUSR2, so they stop cleanly and the exit code is 75. Started by a launcher (or with one
// rank), it runs the stage's body on this process's rank.
#include <functional>
#include <string>
#include <vector>

#include "pipeline/config/config.h"
#include "trainer/distributed/communicator.h"

namespace mg {

struct RankLaunch {
  std::string stage;                    // the CLI verb the ranks run
  int ranks = 1;                        // the stage's <section>.ranks
  std::string mpirun;                   // the stage's <section>.mpirun
  std::string field;                    // "<section>.mpirun": named when it cannot start
  std::string config_file;              // where the resolved config for the ranks is written
  std::vector<std::string> extra_args;  // the stage's flags, passed on
};

// Self-launch as above, or: makes the communicator and, with several ranks, tags each log
// line with the rank and shares run.threads among the ranks of a node; then returns
// body(comm).
int run_on_ranks(const Config& c, const RankLaunch& launch, const std::function<int(Communicator&)>& body);

}  // namespace mg
