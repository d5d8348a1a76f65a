#pragma once
// The loader conventions (docs/motion-representation.md#loader-conventions) applied once, in `prepare`:
//   1. clip filter min_len <= R < max_len (R = feature rows; min_len 0 = the dataset's
//      default, 40 HumanML3D / 24 KIT) — a clip outside is dropped with its captions;
//   2. segment captions (non-zero start/end) are kept, with their spans in seconds, only
//      if their rows [floor(fps*start), floor(fps*end)) satisfy the same filter;
//      whole-clip captions (0.0#0.0) are always kept;
//   a clip left without captions is dropped. Drops are counted in a SkipLog.
// The plan fixes every kept clip's place in the packed /features (offsets), so the
// extraction threads can write their rows directly into one buffer.
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/motion/skeleton.h"
#include "dataprep/prepare/raw_clip.h"
#include "dataprep/prepare/skip_log.h"

namespace mg {

// nullptr if `rows` passes the clip filter, else the reason ("shorter than min_len").
const char* length_skip_reason(int64_t rows, int min_len, int max_len, const Skeleton& sk);
int effective_min_len(int min_len, const Skeleton& sk);  // 0 -> sk.min_rows

struct PlannedClip {
  size_t source = 0;              // index into PreparedSource::raw or ::given
  std::string id;
  int64_t rows = 0;               // R
  std::vector<Caption> captions;  // kept captions
};

struct ClipPlan {
  std::vector<PlannedClip> clips;
  std::vector<int64_t> offsets;   // (N+1) packed row offsets
  int64_t dropped_captions = 0;
};

// `rows[i]`, `captions[i]`, `ids[i]` describe source clip i. Skips go to `clip_skips`,
// dropped segment captions to `caption_skips`.
ClipPlan plan_clips(const std::vector<std::string>& ids, const std::vector<int64_t>& rows,
                    const std::vector<const std::vector<Caption>*>& captions, int min_len,
                    int max_len, const Skeleton& sk, SkipLog& clip_skips, SkipLog& caption_skips);

}  // namespace mg
