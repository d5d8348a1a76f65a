#include "trainer/evaluator/evaluator_data.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
#include <set>

#include "core/error.h"
#include "core/random.h"
#include "core/file_digest_cache.h"
#include "dataprep/motion/normalization.h"
#include "trainer/evaluator/evaluator_trainer.h"

namespace mg {

namespace {

constexpr uint64_t kVocabStream = 14;

// The words of the train captions seen at least `min_count` times (most frequent first,
// then alphabetical), plus sos, eos and unk, with small seeded initial vectors.
WordVectors learned_vocab(const std::vector<TextMotionPair>& train, int min_count, int dim, uint64_t seed) {
  std::map<std::string, int64_t> counts;
  for (const auto& p : train)
    for (const auto& w : p.words) ++counts[w.word];
  std::vector<std::pair<int64_t, std::string>> order;
  for (const auto& [w, n] : counts)
    if (n >= min_count && w != "sos" && w != "eos" && w != "unk") order.emplace_back(-n, w);
  std::sort(order.begin(), order.end());
  std::vector<std::string> words = {"sos", "eos", "unk"};
  for (const auto& [n, w] : order) words.push_back(w);
  SplitMix64 rng(seed, {kVocabStream});
  std::vector<float> data(words.size() * size_t(dim));
  for (float& v : data) v = float(rng.uniform(-0.5, 0.5));
  return WordVectors(std::move(words), std::move(data), dim);
}

void require_pool(const std::vector<TextMotionPair>& pairs, const std::string& split, const std::string& path) {
  std::set<int64_t> motions;
  for (const auto& p : pairs) motions.insert(p.motion);
  if (int(motions.size()) < kRetrievalPool)
    throw bad_input("split '" + split + "' has " + std::to_string(motions.size()) + " captioned motions; an " +
                    "R-Precision pool needs " + std::to_string(kRetrievalPool)).file(path).field("/splits/" + split)
        .hint("use a larger dataset or a larger val/test share");
}

}  // namespace

EvaluatorData load_evaluator_data(const EvaluatorTrainJob& job) {
  const EvaluatorTrainOptions& o = job.opts;
  if (o.movement_window < 8 || o.movement_window % 4 != 0)
    throw bad_input("must be a multiple of 4, at least 8").field("evaluator_train.movement_window");
  EvaluatorData d{read_motions(job.motions_path), cached_sha256_file(job.motions_path), {}, {}, {}, {}, {},
                  WordVectors({"unk"}, {0.f}, 1), true};
  MotionsFile& m = d.motions;
  check_stats(m.mean, m.std, m.feature_dim, job.motions_path);
  normalize_rows(m.features.data(), m.offsets.back(), m.feature_dim, m.mean, m.std);
  d.train = text_motion_pairs(m, "train", o.min_frames, job.motions_path);
  d.val = text_motion_pairs(m, "val", o.min_frames, job.motions_path);
  d.test = text_motion_pairs(m, "test", o.min_frames, job.motions_path);
  require_pool(d.val, "val", job.motions_path);
  require_pool(d.test, "test", job.motions_path);
  if (int64_t(d.train.size()) < o.micro_batch)
    throw bad_input("the train split has " + std::to_string(d.train.size()) + " caption pairs, fewer than one " +
                    "micro-batch").file(job.motions_path).field("evaluator_train.micro_batch");
  for (int32_t c : m.splits.at("train"))
    if (m.rows(c) >= o.movement_window) {
      d.window_clips.push_back(c);
      d.window_rows.push_back(m.rows(c));
    }
  if (d.window_clips.empty())
    throw bad_input("no train clip has " + std::to_string(o.movement_window) + " frames").file(job.motions_path)
        .field("evaluator_train.movement_window");
  d.learn_words = o.glove_vectors.empty();
  if (d.learn_words) {
    d.vocab = learned_vocab(d.train, o.min_word_count, o.word_dim, uint64_t(job.seed));
  } else {
    if (o.glove_words.empty()) throw bad_input("glove_vectors needs glove_words").field("evaluator_train.glove_words");
    d.vocab = WordVectors(o.glove_vectors, o.glove_words);
  }
  return d;
}

std::vector<int64_t> evaluation_order(const std::vector<TextMotionPair>& pairs, uint64_t seed) {
  std::vector<int64_t> firsts;
  std::set<int64_t> seen;
  for (size_t i = 0; i < pairs.size(); ++i)
    if (seen.insert(pairs[i].motion).second) firsts.push_back(int64_t(i));
  SplitMix64 rng(seed);
  std::vector<int64_t> out;
  for (int64_t k : shuffled_range(int64_t(firsts.size()), rng)) out.push_back(firsts[size_t(k)]);
  return out;
}

std::vector<float> raw_rows(const MotionsFile& m, int64_t motion, const RowRange& range) {
  const int dim = m.feature_dim;
  const float* src = m.clip_features(motion) + range.begin * dim;
  std::vector<float> v(src, src + range.rows * dim);
  denormalize_rows(v.data(), range.rows, dim, m.mean, m.std);
  return v;
}

}  // namespace mg
