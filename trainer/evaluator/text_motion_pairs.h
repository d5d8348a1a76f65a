#pragma once
// The (caption, motion span) pairs an evaluator learns and is scored on: every caption
// of every motion of a split whose span has at least min_frames rows; a caption with a
// time span (start < end, seconds) pairs with those rows only.
#include <cstdint>
#include <string>
#include <vector>

#include "core/random.h"
#include "dataprep/h5/motions_file.h"
#include "trainer/evaluator/text_features.h"

namespace mg {

struct TextMotionPair {
  int64_t motion = 0;            // clip index in motions.h5
  int64_t begin = 0, end = 0;    // rows [begin, end) of the clip
  std::string text;              // the caption (negatives never share it)
  std::vector<TaggedWord> words;
};

// mg::Error (BadInput) naming `path` when the split is absent or yields no pair.
std::vector<TextMotionPair> text_motion_pairs(const MotionsFile& m, const std::string& split, int min_frames,
                                              const std::string& path);

// The rows an example of `pair` takes: a length that is a multiple of 4 (one unit
// shorter with probability 1/3, as text-to-motion's loader), at most max_frames, at a
// uniformly random offset, drawn from `rng`; deterministic = the first
// min(max_frames, floor(len/4)*4) rows (evaluation).
struct RowRange {
  int64_t begin = 0, rows = 0;
};
RowRange crop_pair(const TextMotionPair& pair, int max_frames, SplitMix64* rng);

}  // namespace mg
