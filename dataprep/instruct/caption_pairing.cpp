#include "dataprep/instruct/caption_pairing.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace mg {
namespace {

// Code index of time t (seconds) in a sequence whose first encoded row is `start`. The
// tiny epsilon keeps a boundary such as 0.2 s * 20 fps = 3.9999999999999996 on its
// intended code.
int64_t code_at(double t, double fps, int64_t start, int downsample) {
  return int64_t(std::floor((t * fps - double(start)) / downsample + 1e-9));
}

// The codes [begin, end) a caption covers; begin == end when it covers none.
CaptionSlice slice_of(const MotionCaptions& c, int32_t k, const CodesFile& codes, int64_t seq,
                      bool honour_spans) {
  const int64_t len = codes.length(seq);
  const bool whole = c.start[k] == 0 && c.end[k] == 0;
  if (!honour_spans || whole) return {k, 0, int32_t(len)};
  const int64_t b = std::clamp<int64_t>(code_at(c.start[k], c.fps, codes.start[seq], codes.downsample), 0, len);
  const int64_t e = std::clamp<int64_t>(code_at(c.end[k], c.fps, codes.start[seq], codes.downsample), b, len);
  return {k, int32_t(b), int32_t(e)};
}

}  // namespace

CaptionPairing pair_captions(const MotionCaptions& captions, const CodesFile& codes,
                             const InstructOptions& o, const std::string& codes_path) {
  std::vector<std::vector<int32_t>> of_clip(size_t(captions.clips));
  for (int32_t k = 0; k < int32_t(captions.size()); ++k) of_clip[captions.motion[k]].push_back(k);

  const bool honour = o.spans == "honour";
  CaptionPairing p;
  p.per_sequence.resize(size_t(codes.sequences()));
  for (int64_t i = 0; i < codes.sequences(); ++i) {
    const int32_t clip = codes.motion[i];
    if (clip < 0 || clip >= captions.clips)
      throw bad_input("sequence refers to clip " + std::to_string(clip) + " but motions.h5 has " +
                      std::to_string(captions.clips) + " clips")
          .file(codes_path).field("/motion").row(i)
          .hint("codes.h5 was made from another motions.h5; re-run `motiongpt tokenize`");
    for (int32_t k : of_clip[clip]) {
      if (captions.text[k].empty()) { ++p.empty_text; continue; }
      CaptionSlice s = slice_of(captions, k, codes, i, honour);
      const bool is_span = s.end - s.begin < codes.length(i);
      if (s.end == s.begin || (is_span && s.end - s.begin < o.min_span_codes)) {
        ++p.short_span;
        continue;
      }
      p.per_sequence[i].push_back(s);
    }
  }
  return p;
}

}  // namespace mg
