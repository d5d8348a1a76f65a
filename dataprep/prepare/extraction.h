#pragma once
// The second half of `prepare`: planned clips -> packed features, in parallel.
#include <cstdint>

#include "dataprep/prepare/clip_plan.h"
#include "dataprep/prepare/prepare_source.h"

namespace mg {

// Writes the (rows, D) features of plan.clips[k] at row plan.offsets[k] of `features`
// (sumR x D, preallocated): extracted from src.raw (freeing each clip's positions once
// done, to bound memory) or copied from src.given. Runs on `threads` threads with a
// progress line; output is identical for any thread count. Returns the frames extracted.
int64_t fill_features(PreparedSource& src, const ClipPlan& plan, int threads, float* features);

}  // namespace mg
