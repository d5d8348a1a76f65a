#pragma once
// `evaluator-import`: a converted T2M evaluator (the released text_mot_match weights as
// safetensors, its meta mean/std, GloVe vectors and word list) checked strictly — every
// tensor name and shape, statistics of the feature dim, word vectors of the text
// encoder's width — and copied into an evaluator folder, the layout evaluator-train
// writes (docs/formats.md#evaluator-weights).
#include <cstdint>
#include <string>

#include "trainer/evaluator/text_motion_evaluator.h"

namespace mg {

// Returns the number of weight tensors; mg::Error (BadInput) naming the file on any
// mismatch, in which case nothing is written.
int64_t import_evaluator(const EvaluatorFiles& source, const std::string& dest_dir, int feature_dim);

}  // namespace mg
