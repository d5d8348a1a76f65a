#include "trainer/evaluate/evaluator_import.h"

#include "core/atomic_file.h"
#include "trainer/evaluate/t2m_evaluator.h"

namespace mg {

int64_t import_evaluator(const std::string& source, const std::string& dest, int64_t feature_dim) {
  T2mEvaluator ev(feature_dim);
  ev.load(source);
  write_file_atomically(dest, read_file(source));
  return int64_t(ev.named_tensors().size());
}

}  // namespace mg
