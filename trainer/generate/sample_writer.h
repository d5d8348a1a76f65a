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
// pose condition: the first / last ones for init / last / inbetween (predict as init,
// inbetween_notext as inbetween), and for key the windows where the answer holds the key
// codes in order (the first such match; keys it does not reach are not marked); none
// for t2m and m2t (whose condition is the whole motion).
std::vector<int64_t> condition_windows(TaskKind task, const std::vector<int64_t>& codes,
                                       const std::vector<int64_t>& condition);
// The frames of those windows, `downsample` frames each.
std::vector<int64_t> condition_frames(TaskKind task, const std::vector<int64_t>& codes,
                                      const std::vector<int64_t>& condition, int downsample);
// The frames of code windows, `downsample` frames each, in the windows' order.
template <typename Index>
std::vector<int64_t> frames_of_windows(const std::vector<Index>& windows, int downsample) {
  std::vector<int64_t> frames;
  for (Index w : windows)
    for (int u = 0; u < downsample; ++u) frames.push_back(int64_t(w) * downsample + u);
  return frames;
}
std::vector<int64_t> condition_frames(const SampleResult& r, int downsample);

}  // namespace mg
