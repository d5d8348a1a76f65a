#include "dataprep/prepare/clip_plan.h"

#include "dataprep/layout/caption_file.h"

namespace mg {

int effective_min_len(int min_len, const Skeleton& sk) { return min_len > 0 ? min_len : sk.min_rows; }

const char* length_skip_reason(int64_t rows, int min_len, int max_len, const Skeleton& sk) {
  if (rows < effective_min_len(min_len, sk)) return "shorter than data.min_len rows";
  if (rows >= max_len) return "not shorter than data.max_len rows";
  return nullptr;
}

ClipPlan plan_clips(const std::vector<std::string>& ids, const std::vector<int64_t>& rows,
                    const std::vector<const std::vector<Caption>*>& captions, int min_len,
                    int max_len, const Skeleton& sk, SkipLog& clip_skips, SkipLog& caption_skips) {
  ClipPlan plan;
  plan.offsets.push_back(0);
  const int lo = effective_min_len(min_len, sk);
  for (size_t i = 0; i < ids.size(); ++i) {
    if (const char* why = length_skip_reason(rows[i], min_len, max_len, sk)) {
      clip_skips.add(why, ids[i] + " (" + std::to_string(rows[i]) + " rows)");
      continue;
    }
    PlannedClip c{i, ids[i], rows[i], {}};
    for (const Caption& cap : *captions[i]) {
      int64_t len = caption_rows(cap, sk.fps, rows[i]).length();
      if (is_whole_clip(cap) || (len >= lo && len < max_len)) {
        c.captions.push_back(cap);
      } else {
        caption_skips.add("segment caption outside the length filter", ids[i] + " [" +
                          std::to_string(cap.start) + " s, " + std::to_string(cap.end) + " s]");
        ++plan.dropped_captions;
      }
    }
    if (c.captions.empty()) {
      clip_skips.add("no captions", ids[i]);
      continue;
    }
    plan.offsets.push_back(plan.offsets.back() + c.rows);
    plan.clips.push_back(std::move(c));
  }
  return plan;
}

}  // namespace mg
