#pragma once
// Self-launch of the data-parallel stages (finetune, evaluator-train, evaluate): started
// without an MPI launcher and with ranks > 1 (e.g. by `pipeline run`), a stage
// re-executes itself under `<mpirun> -np ranks` with the resolved config and returns
// mpirun's exit code; SIGTERM/SIGINT reach the ranks through mpirun as SIGUSR2, so they
// stop cleanly and the exit code is 75.
#include <string>
#include <vector>

#include "pipeline/config/config.h"

namespace mg {

// Writes the resolved config to <run_dir>/config.yaml and runs
// `<mpirun> --allow-run-as-root --oversubscribe -np ranks <this executable> <stage>
//  --config <run_dir>/config.yaml <extra_args>`. `field` names the mpirun setting in errors.
int launch_under_mpirun(const Config& c, const std::string& stage, int ranks, const std::string& mpirun,
                        const std::string& field, const std::string& run_dir,
                        const std::vector<std::string>& extra_args);

}  // namespace mg
