#pragma once
// The test items of `evaluate`: each codes.h5 sequence of the split that encodes its
// clip from frame 0 (augmentation crops are skipped), with every whole-clip caption of
// its motion (a repeat picks one) and the ground truth of the frames its codes cover,
// both normalized with motions.h5's statistics (the VQ-VAE space, where Recon is
// measured) and in feature units (what the evaluator normalizes with its own).
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/h5/codes_file.h"
#include "dataprep/h5/motions_file.h"
#include "trainer/evaluate/evaluate_options.h"
#include "trainer/evaluator/text_features.h"

namespace mg {

struct EvalItem {
  int32_t motion = 0;                          // index into motions.h5 /ids
  std::vector<int64_t> codes;                  // (L) ground-truth codes
  std::vector<std::string> captions;           // whole-clip captions (at least one)
  std::vector<std::vector<TaggedWord>> words;  // their evaluator words
  std::vector<float> features;                 // (4L, D) normalized ground truth
  std::vector<float> raw;                      // (4L, D) in feature units
  int64_t frames = 0;                          // 4L
};

// `motions` is motions.h5's index (read_motions_index); only the chosen items' rows are
// read, through `rows`. mg::Error (BadInput) when the split is missing or empty, or a
// motion has no caption.
std::vector<EvalItem> select_eval_items(const MotionsFile& motions, const MotionRowsReader& rows,
                                        const CodesFile& codes, const EvaluateOptions& opts,
                                        const std::string& codes_path);

}  // namespace mg
