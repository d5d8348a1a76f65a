#pragma once
// A stage run as a process of its own: this executable started again as
// `[prefix...] <this executable> <stage> --config <config_file> <extra_args>`, with the
// resolved config written to config_file first. What mpirun's ranks run (mpi_launch.h),
// and how `pipeline run` gives a stage the OpenMP defaults of its own work
// (trainer/runtime/launch_defaults/omp_defaults.h). SIGTERM/SIGINT reach the child as
// SIGUSR2, its stop request (trainer/training/stop_signal.h); a second signal is passed on
// as it is.
#include <string>
#include <vector>

#include "pipeline/config/config.h"

namespace mg {

struct StageProcess {
  std::string stage;                    // the CLI verb the process runs
  std::string config_file;              // where the resolved config is written
  std::vector<std::string> extra_args;  // the stage's flags, passed on
};

// Runs the process and returns its exit code (128 + the signal when a signal ended it).
// `prefix` is the launcher in front of the executable (mpirun and its options), empty to
// start it directly; `field` is the config key named when the first word cannot start.
int run_stage_process(const Config& c, const StageProcess& p, const std::vector<std::string>& prefix,
                      const std::string& field);

}  // namespace mg
