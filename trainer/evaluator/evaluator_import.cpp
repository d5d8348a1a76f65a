#include "trainer/evaluator/evaluator_import.h"

#include "core/atomic_file.h"
#include "trainer/evaluator/evaluator_trainer.h"

namespace mg {

int64_t import_evaluator(const EvaluatorFiles& source, const std::string& dest_dir, int feature_dim) {
  const TextMotionEvaluator check(source, feature_dim, torch::kCPU);  // loads and cross-checks all five
  const int64_t tensors = int64_t(T2mEvaluator::from_file(source.weights, feature_dim).named_tensors().size());
  make_dirs(dest_dir);
  const EvaluatorFiles dest = evaluator_files(dest_dir);
  write_file_atomically(dest.weights, read_file(source.weights));
  write_file_atomically(dest.mean, read_file(source.mean));
  write_file_atomically(dest.std, read_file(source.std));
  write_file_atomically(dest.vectors, read_file(source.vectors));
  write_file_atomically(dest.words, read_file(source.words));
  return tensors;
}

}  // namespace mg
