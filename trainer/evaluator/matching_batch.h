#pragma once
// One contrastive group of evaluator-train's matching phase, as tensors, and its loss.
// Shapes: B pairs, T longest crop (frames, a multiple of 4), D features, W = max_words + 2.
#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "trainer/evaluator/text_features.h"
#include "trainer/evaluator/text_motion_pairs.h"

namespace mg {

struct MatchingBatch {
  torch::Tensor motions;   // (B, T, D) normalized features, zero-padded
  torch::Tensor lengths;   // (B) int64 frames
  torch::Tensor word_ids;  // (B, W) int64 rows of the word table
  torch::Tensor pos;       // (B, W, 15) one-hots
  torch::Tensor text_lengths;  // (B) int64
  torch::Tensor negative;  // (B) int64: the motion each text is pushed away from
  torch::Tensor negative_ok;   // (B) float: 0 where that motion's caption is the same text
};

// The group of `pairs` (indices into `all`), crops drawn from `rng` (nullptr: the
// deterministic evaluation crop), negatives paired by a shift in [1, B-1] drawn from `rng`
// (B > 1). `features` are the normalized rows of motions.h5.
MatchingBatch make_matching_batch(const std::vector<TextMotionPair>& all, const std::vector<int64_t>& pairs,
                                  const MotionsFile& features, const WordVectors& vocab, int max_frames,
                                  int max_words, SplitMix64* rng, const torch::Device& device);

// Sum over the group of the contrastive loss with margin m (Hadsell et al.; the T2M
// evaluator's): d(t_i, m_i)^2 for positives plus max(0, m - d(t_i, m_neg(i)))^2 for
// valid negatives. Also returns the summed positive and negative distances (for logs).
struct ContrastiveSums {
  torch::Tensor loss;       // scalar, differentiable
  double positive_distance = 0, negative_distance = 0;
  int64_t negatives = 0;
};
ContrastiveSums contrastive_loss_sum(const torch::Tensor& text, const torch::Tensor& motion,
                                     const MatchingBatch& batch, double margin);

}  // namespace mg
