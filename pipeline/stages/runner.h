#pragma once
// `motiongpt pipeline run`: runs the pipeline stages in order, skipping each stage whose
// outputs exist and whose stamp (config sections + input hashes) still matches.
#include <string>

#include "pipeline/config/config.h"
#include "pipeline/stages/stage.h"

namespace mg {

struct PipelineRange {
  std::string from;   // first stage to consider (empty = the first)
  std::string to;     // last stage to run (empty = the last)
  bool force = false; // run even when up to date
};

// Returns the exit code of the first failing stage, or 0.
int run_pipeline(const Config& config, const PipelineRange& range);

// The fingerprint of a stage for this config: sha256 over its config sections, the run
// seed and device, and the content hash of every input (folders: listing with sizes
// and modification times).
std::string stage_fingerprint(const Stage& stage, const Config& config);
// Where the stamp of `stage` lives: <work_dir>/.stamps/<stage>.json
std::string stamp_path(const Stage& stage, const Config& config);
// True when every output exists and the recorded stamp equals the fingerprint.
bool stage_up_to_date(const Stage& stage, const Config& config);
// Records the stamp after a successful run.
void record_stamp(const Stage& stage, const Config& config);

}  // namespace mg
