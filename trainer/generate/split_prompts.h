#pragma once
// The prompts of `generate --from-split` (what `pipeline run` generates): samples of
// held-out motions, so that a run shows each task on motions the model was not trained
// on.
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/instruct/instruct_options.h"
#include "trainer/generate/generate.h"
#include "trainer/generate/generate_options.h"

namespace mg {

// Where a split prompt comes from: rows [start, start + rows) of motions.h5 clip `clip`
// (what its codes encode), and the frames of those rows its condition was taken from —
// the ground truth report.html plays beside the answer.
struct PromptSource {
  int64_t clip = 0, start = 0, rows = 0;
  std::vector<int64_t> condition_frames;
};

// For each of opts.tasks, opts.samples_per_task prompts from the first motions of split
// opts.split (in codes.h5 order) that have a caption and codes: the motion's first
// caption is the text (none for the tasks without one), and the condition is drawn from
// its codes by the rule `instruct` uses (instruct options, seeded by (seed, motion,
// task); m2t: all its codes). Named "<task>_<motion id>".
// mg::Error (BadInput) naming codes.h5 when the split is missing or yields no prompt.
// `sources` (optional) receives each prompt's PromptSource, in the same order.
std::vector<PromptSpec> split_prompts(const std::string& motions_path, const std::string& codes_path,
                                      const GenerateOptions& opts, const InstructOptions& instruct,
                                      uint64_t seed, std::vector<PromptSource>* sources = nullptr);

}  // namespace mg
