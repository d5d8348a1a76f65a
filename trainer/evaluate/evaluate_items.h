#pragma once
// The test items of `evaluate`: each codes.h5 sequence of the split that encodes its
// clip from frame 0 (augmentation crops are skipped), with one whole-clip caption
// (the first, else the first of any span) and the ground-truth features of the frames
// its codes cover, normalized with motions.h5's statistics (the VQ-VAE space).
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/h5/codes_file.h"
#include "dataprep/h5/motions_file.h"
#include "trainer/evaluate/evaluate_options.h"

namespace mg {

struct EvalItem {
  int32_t motion = 0;               // index into motions.h5 /ids
  std::vector<int64_t> codes;       // (L) ground-truth codes
  std::string caption, tokens;      // text and its word/POS tokens
  std::vector<float> features;      // (4L, D) normalized ground truth
  int64_t frames = 0;               // 4L
};

// mg::Error (BadInput) when the split is missing or empty, or a motion has no caption.
std::vector<EvalItem> select_eval_items(const MotionsFile& motions, const CodesFile& codes,
                                        const EvaluateOptions& opts, const std::string& codes_path);

}  // namespace mg
