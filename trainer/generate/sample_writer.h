#pragma once
// The files of one generated sample (see generate.h).
#include <string>
#include <vector>

#include "core/json.h"
#include "trainer/generate/generate.h"

namespace mg {

// Writes <job.output_dir>/<name>/...; returns that folder. Each file is atomic; the
// folder's sample.json is written last.
std::string write_sample(const GenerateJob& job, const SampleResult& r);

// The index entry of a sample: {name, task, text, [caption (m2t)], parsed, codes (count), dir}.
Json sample_index_entry(const SampleResult& r);
// <output_dir>/index.json, the entries in order, written atomically.
void write_sample_index(const std::string& output_dir, const std::vector<Json>& entries);

// Windows (code positions) of a generated motion, codes in time order, that show the
// pose condition, ascending: the first / last as many as the condition has for init /
// last (predict as init), the first and the last of `split` for inbetween (and
// inbetween_notext), key_windows for key; none for t2m and m2t (whose condition is the
// whole motion).
std::vector<int64_t> condition_windows(TaskKind task, const std::vector<int64_t>& codes,
                                       const std::vector<int64_t>& condition, const ConditionSplit& split);
// The windows where `codes` hold the `keys` in order (the first such match, greedy; keys
// it does not reach are not marked).
std::vector<int64_t> key_windows(const std::vector<int64_t>& codes, const std::vector<int64_t>& keys);
// The frames of condition_windows, `downsample` frames each.
std::vector<int64_t> condition_frames(TaskKind task, const std::vector<int64_t>& codes,
                                      const std::vector<int64_t>& condition, const ConditionSplit& split,
                                      int downsample);
// The frames of code windows, `downsample` frames each, in the windows' order.
template <typename Index>
std::vector<int64_t> frames_of_windows(const std::vector<Index>& windows, int downsample) {
  std::vector<int64_t> frames;
  for (Index w : windows)
    for (int u = 0; u < downsample; ++u) frames.push_back(int64_t(w) * downsample + u);
  return frames;
}
std::vector<int64_t> condition_frames(const SampleResult& r, const ConditionSplit& split, int downsample);

}  // namespace mg
