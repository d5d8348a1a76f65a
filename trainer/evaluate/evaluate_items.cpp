#include "trainer/evaluate/evaluate_items.h"

#include "core/error.h"
#include "dataprep/motion/normalization.h"

namespace mg {

std::vector<EvalItem> select_eval_items(const MotionsFile& motions, const MotionRowsReader& rows,
                                        const CodesFile& codes, const EvaluateOptions& opts,
                                        const std::string& codes_path) {
  auto split = codes.splits.find(opts.split);
  if (split == codes.splits.end() || split->second.empty())
    throw bad_input("split '" + opts.split + "' is missing or empty").file(codes_path).field("/splits");
  // Whole-clip captions of each motion; a motion with span captions only uses those.
  std::vector<std::vector<size_t>> whole(motions.ids.size()), any(motions.ids.size());
  for (size_t c = 0; c < motions.caption_motion.size(); ++c) {
    const size_t m = size_t(motions.caption_motion[c]);
    any[m].push_back(c);
    if (motions.caption_start[c] == 0 && motions.caption_end[c] == 0) whole[m].push_back(c);
  }
  const int dim = motions.feature_dim;
  std::vector<EvalItem> items;
  for (int32_t s : split->second) {
    if (codes.start[size_t(s)] != 0 || codes.ids[size_t(s)].find('#') != std::string::npos) continue;
    EvalItem it;
    it.motion = codes.motion[size_t(s)];
    const auto& caps = whole[size_t(it.motion)].empty() ? any[size_t(it.motion)] : whole[size_t(it.motion)];
    if (caps.empty())
      throw bad_input("motion '" + motions.ids[size_t(it.motion)] + "' has no caption").field("/captions");
    for (size_t c : caps) {
      it.captions.push_back(motions.caption_text[c]);
      it.words.push_back(caption_words(motions.caption_text[c], motions.caption_tokens[c]));
    }
    for (int64_t k = codes.offsets[size_t(s)]; k < codes.offsets[size_t(s) + 1]; ++k)
      it.codes.push_back(codes.codes[size_t(k)]);
    it.frames = int64_t(it.codes.size()) * codes.downsample;
    if (it.codes.empty() || it.frames > motions.rows(it.motion)) continue;
    it.raw = rows.rows(it.motion, 0, it.frames);
    it.features = it.raw;
    normalize_rows(it.features.data(), it.frames, dim, motions.mean, motions.std);
    items.push_back(std::move(it));
    if (opts.max_items > 0 && int64_t(items.size()) >= opts.max_items) break;
  }
  if (items.empty()) throw bad_input("no evaluable sequence in split '" + opts.split + "'").file(codes_path);
  return items;
}

}  // namespace mg
