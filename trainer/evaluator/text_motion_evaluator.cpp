#include "trainer/evaluator/text_motion_evaluator.h"

#include <algorithm>

#include "core/error.h"
#include "dataprep/npy/npy.h"
#include "trainer/evaluator/metrics.h"

namespace mg {

namespace {
constexpr int64_t kBatch = 64;  // items embedded per forward

std::vector<float> read_stats(const std::string& path, int dim) {
  std::vector<float> v = read_npy_f32(path);
  if (int(v.size()) != dim)
    throw bad_input("has " + std::to_string(v.size()) + " values, the features " + std::to_string(dim)).file(path);
  for (float x : v)
    if (!std::isfinite(x)) throw bad_input("holds a value that is not finite").file(path);
  return v;
}
}  // namespace

TextMotionEvaluator::TextMotionEvaluator(const EvaluatorFiles& f, int feature_dim, const torch::Device& device)
    : TextMotionEvaluator(T2mEvaluator::from_file(f.weights, feature_dim), read_stats(f.mean, feature_dim),
                          read_stats(f.std, feature_dim), WordVectors(f.vectors, f.words), device) {}

TextMotionEvaluator::TextMotionEvaluator(T2mEvaluator net, std::vector<float> mean, std::vector<float> std,
                                         WordVectors words, const torch::Device& device)
    : net_(std::move(net)), mean_(std::move(mean)), std_(std::move(std)), words_(std::move(words)), device_(device) {
  if (words_.dim() != net_.dims().word_dim)
    throw bad_input("word vectors have " + std::to_string(words_.dim()) + " dims, the text encoder takes " +
                    std::to_string(net_.dims().word_dim)).field("evaluate.glove_vectors");
  for (float s : std_)
    if (!(s > 0)) throw bad_input("evaluator std has a value that is not positive").field("evaluate.evaluator_std");
  net_.to(device_);
  net_.train(false);
}

torch::Tensor TextMotionEvaluator::embed_motions(const std::vector<MotionView>& motions, int64_t max_frames) {
  const int dim = feature_dim();
  std::vector<torch::Tensor> out;
  for (size_t b0 = 0; b0 < motions.size(); b0 += kBatch) {
    const size_t b1 = std::min(motions.size(), b0 + size_t(kBatch));
    int64_t longest = 4;
    std::vector<int64_t> lengths;
    for (size_t i = b0; i < b1; ++i) {
      if (motions[i].dim != dim) throw internal_error("embed_motions: feature dim differs from the evaluator's");
      lengths.push_back(std::max<int64_t>(4, std::min(max_frames, motions[i].frames) / 4 * 4));
      longest = std::max(longest, lengths.back());
    }
    auto x = torch::zeros({int64_t(b1 - b0), longest, dim});
    float* dst = x.data_ptr<float>();
    for (size_t i = b0; i < b1; ++i) {
      const MotionView& m = motions[i];
      const int64_t rows = std::min(lengths[i - b0], m.frames);
      for (int64_t r = 0; r < rows; ++r)
        for (int d = 0; d < dim; ++d)
          dst[(int64_t(i - b0) * longest + r) * dim + d] = (m.data[r * dim + d] - mean_[size_t(d)]) / std_[size_t(d)];
    }
    out.push_back(net_.embed_motions(x.to(device_), torch::tensor(lengths)).to(torch::kCPU));
  }
  return torch::cat(out);
}

torch::Tensor TextMotionEvaluator::embed_texts(const std::vector<std::vector<TaggedWord>>& captions, int max_words) {
  std::vector<torch::Tensor> out;
  const int64_t slots = max_words + 2, classes = net_.dims().pos_dim, wd = words_.dim();
  for (size_t b0 = 0; b0 < captions.size(); b0 += kBatch) {
    const size_t b1 = std::min(captions.size(), b0 + size_t(kBatch));
    const int64_t n = int64_t(b1 - b0);
    std::vector<float> w, p;
    std::vector<int64_t> lengths;
    for (size_t i = b0; i < b1; ++i) {
      EncodedText e = encode_caption(captions[i], words_, max_words);
      w.insert(w.end(), e.words.begin(), e.words.end());
      p.insert(p.end(), e.pos.begin(), e.pos.end());
      lengths.push_back(e.length);
    }
    auto words = torch::from_blob(w.data(), {n, slots, wd}).clone().to(device_);
    auto pos = torch::from_blob(p.data(), {n, slots, classes}).clone().to(device_);
    out.push_back(net_.embed_texts(words, pos, torch::tensor(lengths)).to(torch::kCPU));
  }
  return torch::cat(out);
}

RetrievalScore score_retrieval(const torch::Tensor& texts, const torch::Tensor& motions, int pool,
                               const std::string& field) {
  const int64_t n = texts.size(0);
  if (n < pool || motions.size(0) != n)
    throw bad_input("R-Precision needs at least one pool of " + std::to_string(pool) + " items, there are " +
                    std::to_string(n)).field(field);
  RetrievalScore s;
  std::vector<int64_t> hits(3, 0);
  double mm = 0;
  for (int64_t b = 0; b + pool <= n; b += pool) {
    auto d = euclidean_distance_matrix(texts.narrow(0, b, pool), motions.narrow(0, b, pool));
    const auto h = r_precision_hits(d, 3);
    for (int k = 0; k < 3; ++k) hits[size_t(k)] += h[size_t(k)];
    mm += matching_distance_sum(d);
    s.items += pool;
  }
  s.top1 = double(hits[0]) / double(s.items);
  s.top2 = double(hits[1]) / double(s.items);
  s.top3 = double(hits[2]) / double(s.items);
  s.mm_dist = mm / double(s.items);
  return s;
}

}  // namespace mg
