#include "trainer/evaluator/text_motion_pairs.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/random.h"

namespace mg {

std::vector<TextMotionPair> text_motion_pairs(const MotionsFile& m, const std::string& split, int min_frames,
                                              const std::string& path) {
  auto it = m.splits.find(split);
  if (it == m.splits.end()) throw bad_input("has no split '" + split + "'").file(path).field("/splits");
  std::vector<char> in_split(size_t(m.clips()), 0);
  for (int32_t c : it->second) in_split[size_t(c)] = 1;
  std::vector<TextMotionPair> out;
  for (size_t k = 0; k < m.caption_motion.size(); ++k) {
    const int64_t c = m.caption_motion[k];
    if (!in_split[size_t(c)]) continue;
    TextMotionPair p;
    p.motion = c;
    p.end = m.rows(c);
    const double a = m.caption_start[k], b = m.caption_end[k];
    if (a < b) {  // a span caption: its rows (features row r ~ frame r)
      p.begin = std::clamp<int64_t>(std::llround(a * m.fps), 0, p.end);
      p.end = std::clamp<int64_t>(std::llround(b * m.fps), p.begin, p.end);
    }
    if (p.end - p.begin < min_frames) continue;
    p.text = m.caption_text[k];
    p.words = caption_words(m.caption_text[k], m.caption_tokens[k]);
    if (p.words.empty()) continue;
    out.push_back(std::move(p));
  }
  if (out.empty())
    throw bad_input("split '" + split + "' has no caption of a motion with at least " + std::to_string(min_frames) +
                    " frames").file(path).field("/captions");
  return out;
}

RowRange crop_pair(const TextMotionPair& pair, int max_frames, SplitMix64* rng) {
  const int64_t len = pair.end - pair.begin;
  int64_t rows = std::min<int64_t>(max_frames, len) / 4 * 4;
  if (!rng) return {pair.begin, rows};
  if (rows > 4 && rng->below(3) == 0) rows -= 4;
  return {pair.begin + int64_t(rng->below(uint64_t(len - rows + 1))), rows};
}

}  // namespace mg
