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

// For each of opts.tasks, opts.samples_per_task prompts from the first motions of split
// opts.split (in codes.h5 order) that have a caption and codes: the motion's first
// caption is the text, and the condition is drawn from its codes by the rule `instruct`
// uses (instruct options, seeded by (seed, motion, task)). Named "<task>_<motion id>".
// mg::Error (BadInput) naming codes.h5 when the split is missing or yields no prompt.
std::vector<PromptSpec> split_prompts(const std::string& motions_path, const std::string& codes_path,
                                      const GenerateOptions& opts, const InstructOptions& instruct,
                                      uint64_t seed);

}  // namespace mg
