#include "trainer/evaluator/matching_batch.h"

#include <algorithm>

#include "core/error.h"

namespace mg {

MatchingBatch make_matching_batch(const std::vector<TextMotionPair>& all, const std::vector<int64_t>& pairs,
                                  const MotionsFile& m, const WordVectors& vocab, int max_frames, int max_words,
                                  SplitMix64* rng, const torch::Device& device) {
  const int64_t B = int64_t(pairs.size()), dim = m.feature_dim, W = max_words + 2;
  if (B < 2) throw internal_error("a contrastive group needs at least two pairs");
  std::vector<RowRange> crops;
  int64_t longest = 4;
  for (int64_t p : pairs) {
    crops.push_back(crop_pair(all[size_t(p)], max_frames, rng));
    longest = std::max(longest, crops.back().rows);
  }
  MatchingBatch b;
  b.motions = torch::zeros({B, longest, dim});
  std::vector<int64_t> lengths, ids, text_lengths;
  std::vector<float> pos;
  float* dst = b.motions.data_ptr<float>();
  for (int64_t i = 0; i < B; ++i) {
    const TextMotionPair& p = all[size_t(pairs[size_t(i)])];
    const RowRange& c = crops[size_t(i)];
    const float* src = m.clip_features(p.motion) + c.begin * dim;
    std::copy(src, src + c.rows * dim, dst + i * longest * dim);
    lengths.push_back(c.rows);
    EncodedIds e = encode_caption_ids(p.words, vocab, max_words);
    ids.insert(ids.end(), e.ids.begin(), e.ids.end());
    pos.insert(pos.end(), e.pos.begin(), e.pos.end());
    text_lengths.push_back(e.length);
  }
  const int64_t shift = rng ? 1 + int64_t(rng->below(uint64_t(B - 1))) : 1;
  std::vector<int64_t> neg(static_cast<size_t>(B));
  std::vector<float> ok(static_cast<size_t>(B));
  for (int64_t i = 0; i < B; ++i) {
    neg[size_t(i)] = (i + shift) % B;
    ok[size_t(i)] = all[size_t(pairs[size_t(i)])].text == all[size_t(pairs[size_t(neg[size_t(i)])])].text ? 0.f : 1.f;
  }
  b.motions = b.motions.to(device);
  b.lengths = torch::tensor(lengths);
  b.word_ids = torch::tensor(ids).view({B, W}).to(device);
  b.pos = torch::from_blob(pos.data(), {B, W, int64_t(evaluator_pos_classes().size())}).clone().to(device);
  b.text_lengths = torch::tensor(text_lengths);
  b.negative = torch::tensor(neg).to(device);
  b.negative_ok = torch::from_blob(ok.data(), {B}).clone().to(device);
  return b;
}

ContrastiveSums contrastive_loss_sum(const torch::Tensor& text, const torch::Tensor& motion,
                                     const MatchingBatch& batch, double margin) {
  namespace F = torch::nn::functional;
  auto d_pos = F::pairwise_distance(text, motion);                        // (B)
  auto d_neg = F::pairwise_distance(text, motion.index_select(0, batch.negative));
  auto hinge = (margin - d_neg).clamp_min(0);
  ContrastiveSums s;
  s.loss = d_pos.pow(2).sum() + (hinge.pow(2) * batch.negative_ok).sum();
  s.positive_distance = d_pos.sum().item<double>();
  s.negative_distance = (d_neg * batch.negative_ok).sum().item<double>();
  s.negatives = int64_t(batch.negative_ok.sum().item<double>());
  return s;
}

}  // namespace mg
