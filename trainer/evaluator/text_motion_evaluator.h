#pragma once
// A loaded evaluator, ready to embed motions and captions: the networks, the statistics
// its motions are normalized with, and its word vectors. Both the imported T2M evaluator
// (GloVe vectors) and one made by evaluator-train load from the same five files
// (docs/formats.md#evaluator-weights).
#include <torch/torch.h>

#include <string>
#include <vector>

#include "trainer/evaluator/t2m_evaluator.h"
#include "trainer/evaluator/text_features.h"

namespace mg {

struct EvaluatorFiles {
  std::string weights;        // evaluator.safetensors
  std::string mean, std;      // (D) .npy: the evaluator's motion normalization
  std::string vectors, words; // (V, word_dim) .npy and V words, one per line
};

// De-normalized motion features, (frames, dim) row-major.
struct MotionView {
  const float* data = nullptr;
  int64_t frames = 0;
  int dim = 0;
};

class TextMotionEvaluator {
 public:
  // mg::Error (BadInput) naming the file on a missing or mismatched one.
  TextMotionEvaluator(const EvaluatorFiles& files, int feature_dim, const torch::Device& device);
  TextMotionEvaluator(T2mEvaluator net, std::vector<float> mean, std::vector<float> std, WordVectors words,
                      const torch::Device& device);

  // (N, embedding): motions normalized with the evaluator's statistics, cut to their
  // first max_frames rows (lengths floored to whole 4-frame units), embedded in batches.
  torch::Tensor embed_motions(const std::vector<MotionView>& motions, int64_t max_frames = 196);
  // (N, embedding) of captions, at most max_words words each.
  torch::Tensor embed_texts(const std::vector<std::vector<TaggedWord>>& captions, int max_words = 20);

  int feature_dim() const { return int(mean_.size()); }

 private:
  T2mEvaluator net_;
  std::vector<float> mean_, std_;
  WordVectors words_;
  torch::Device device_;
};

// Text-to-motion retrieval in pools of `pool` consecutive items (a final partial pool is
// dropped, as the reference's drop_last): R-Precision top-1/2/3 and MM-Dist.
struct RetrievalScore {
  double top1 = 0, top2 = 0, top3 = 0, mm_dist = 0;
  int64_t items = 0;  // items in whole pools
};
// mg::Error (BadInput) naming `field` when there are fewer than `pool` items.
RetrievalScore score_retrieval(const torch::Tensor& texts, const torch::Tensor& motions, int pool,
                               const std::string& field);

}  // namespace mg
