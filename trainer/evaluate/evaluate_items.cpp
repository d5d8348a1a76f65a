#include "trainer/evaluate/evaluate_items.h"

#include "core/error.h"
#include "trainer/vqvae/motion_norm.h"

namespace mg {

std::vector<EvalItem> select_eval_items(const MotionsFile& motions, const CodesFile& codes,
                                        const EvaluateOptions& opts, const std::string& codes_path) {
  auto split = codes.splits.find(opts.split);
  if (split == codes.splits.end() || split->second.empty())
    throw bad_input("split '" + opts.split + "' is missing or empty").file(codes_path).field("/splits");
  // First whole-clip caption of each motion, else its first caption.
  std::vector<int64_t> caption_of(motions.ids.size(), -1);
  for (size_t c = 0; c < motions.caption_motion.size(); ++c) {
    const int32_t m = motions.caption_motion[c];
    const bool whole = motions.caption_start[c] == 0 && motions.caption_end[c] == 0;
    if (caption_of[size_t(m)] < 0 || (whole && !(motions.caption_start[size_t(caption_of[size_t(m)])] == 0 &&
                                                 motions.caption_end[size_t(caption_of[size_t(m)])] == 0)))
      caption_of[size_t(m)] = int64_t(c);
  }
  const int dim = motions.feature_dim;
  std::vector<EvalItem> items;
  for (int32_t s : split->second) {
    if (codes.start[size_t(s)] != 0 || codes.ids[size_t(s)].find('#') != std::string::npos) continue;
    EvalItem it;
    it.motion = codes.motion[size_t(s)];
    const int64_t cap = caption_of[size_t(it.motion)];
    if (cap < 0) throw bad_input("motion '" + motions.ids[size_t(it.motion)] + "' has no caption").field("/captions");
    it.caption = motions.caption_text[size_t(cap)];
    it.tokens = motions.caption_tokens[size_t(cap)];
    for (int64_t k = codes.offsets[size_t(s)]; k < codes.offsets[size_t(s) + 1]; ++k)
      it.codes.push_back(codes.codes[size_t(k)]);
    it.frames = int64_t(it.codes.size()) * codes.downsample;
    if (it.codes.empty() || it.frames > motions.rows(it.motion)) continue;
    const float* f = motions.clip_features(it.motion);
    it.features.assign(f, f + it.frames * dim);
    normalize_rows(it.features.data(), it.frames, dim, motions.mean, motions.std);
    items.push_back(std::move(it));
    if (opts.max_items > 0 && int64_t(items.size()) >= opts.max_items) break;
  }
  if (items.empty()) throw bad_input("no evaluable sequence in split '" + opts.split + "'").file(codes_path);
  return items;
}

}  // namespace mg
