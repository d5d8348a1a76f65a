#include <unistd.h>

#include "core/build_info.h"
#include "core/log.h"
#include "pipeline/stages/stage.h"
#include "trainer/runtime/compute_threads.h"
#include "trainer/runtime/launch_defaults/flush_denormals.h"

namespace mg {

int run_stage_logged(const Stage& stage, const Config& config, const StageArgs& args) {
  // Every core (or run.threads) for one process; data-parallel recipes share them among
  // their ranks themselves.
  set_compute_threads(threads_per_process(config.run.threads, 1));
  if (!stage.needs_config || !stage.log_file) return stage.run(config, args);
  const std::string previous = log_file();
  set_log_file(config.in_work_dir("logs/" + stage.name + ".log"));
  spdlog::info("{}: {}, pid {}{}", stage.name, build_version(), ::getpid(),
               denormals_flushed() ? ", subnormal floats flushed to zero" : "");
  const int rc = stage.run(config, args);
  // Not restored when the stage throws: the error that ends the process is then logged
  // to the stage's own file.
  set_log_file(previous);
  return rc;
}

}  // namespace mg
