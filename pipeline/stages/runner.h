#pragma once
// `motiongpt pipeline run`: runs the pipeline stages in order, skipping each stage whose
// stamp still matches. A stamp (<work_dir>/.stamps/<stage>.json) records the stage's
// fingerprint (its result-deciding config, the run seed and device, the hash of every
// input) and the state of every output it wrote (a file's size, mtime and inode; a
// folder's listing), so a changed config or input, and an output that was deleted,
// damaged or replaced after the run, each make the stage run again.
#include <string>

#include "pipeline/config/config.h"
#include "pipeline/stages/stage.h"

namespace mg {

struct PipelineRange {
  std::string from;   // first stage to consider (empty = the first)
  std::string to;     // last stage to run (empty = the last)
  bool force = false; // run even when up to date
};

// Holds the work-dir lock for the whole run. Returns the exit code of the first failing
// stage, or 0.
int run_pipeline(const Config& config, const PipelineRange& range);

// Runs one stage or command as `motiongpt <name>` does: a pipeline stage, or a command
// that writes into the work dir, under the work-dir lock. Returns its exit code.
int run_stage_command(const Stage& stage, const Config& config, const StageArgs& args);

// The fingerprint of a stage for this config: sha256 over result_config_text of its
// sections (minus its excluded keys), the run seed and device, and the content hash of
// every input (folders: listing with sizes and modification times).
std::string stage_fingerprint(const Stage& stage, const Config& config);
// Where the stamp of `stage` lives: <work_dir>/.stamps/<stage>.json
std::string stamp_path(const Stage& stage, const Config& config);

struct StampCheck {
  std::string fingerprint;  // computed once: record_stamp takes it after the run
  bool up_to_date = false;  // the stamp has this fingerprint and every output its state
};
StampCheck check_stamp(const Stage& stage, const Config& config);
// Records the stamp after a successful run: `fingerprint` as check_stamp computed it
// before the run (an input changed during the run makes the next run see a mismatch),
// and the outputs as they are now.
void record_stamp(const Stage& stage, const Config& config, const std::string& fingerprint);

}  // namespace mg
