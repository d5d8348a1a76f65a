#pragma once
// `evaluator-import`: a converted T2M evaluator checked strictly (every name and shape,
// see T2mEvaluator::load) and copied into place atomically.
#include <cstdint>
#include <string>

namespace mg {

// Returns the number of tensors; mg::Error (BadInput) naming the file on any mismatch.
int64_t import_evaluator(const std::string& source, const std::string& dest, int64_t feature_dim);

}  // namespace mg
