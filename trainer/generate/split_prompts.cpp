#include "trainer/generate/split_prompts.h"

#include "core/error.h"
#include "core/random.h"
#include "dataprep/h5/codes_file.h"
#include "dataprep/h5/motions_file.h"
#include "dataprep/instruct/conditions.h"
#include "trainer/generate/sample_writer.h"

namespace mg {

std::vector<PromptSpec> split_prompts(const std::string& motions_path, const std::string& codes_path,
                                      const GenerateOptions& opts, const InstructOptions& instruct,
                                      uint64_t seed, std::vector<PromptSource>* sources) {
  const MotionsFile m = read_motions_index(motions_path);  // captions only
  const CodesFile codes = read_codes(codes_path);
  auto split = codes.splits.find(opts.split);
  if (split == codes.splits.end() || split->second.empty())
    throw bad_input("split '" + opts.split + "' is missing or empty").file(codes_path);
  std::vector<int64_t> caption_of(m.ids.size(), -1);
  for (size_t k = 0; k < m.caption_motion.size(); ++k)
    if (caption_of[size_t(m.caption_motion[k])] < 0) caption_of[size_t(m.caption_motion[k])] = int64_t(k);
  std::vector<PromptSpec> prompts;
  for (const auto& name : opts.tasks) {
    const TaskKind task = parse_task(name);
    int64_t made = 0;
    for (int32_t s : split->second) {
      if (made == opts.samples_per_task) break;
      const int64_t cap = caption_of[size_t(codes.motion[size_t(s)])];
      if (cap < 0 || codes.length(s) == 0) continue;
      PromptSpec p;
      p.name = name + "_" + codes.ids[size_t(s)];
      if (task_has_caption(task)) p.text = m.caption_text[size_t(cap)];
      p.task = task;
      const int16_t* seq = codes.codes.data() + codes.offsets[size_t(s)];
      const size_t length = size_t(codes.length(s));
      SplitMix64 rng(seed, {uint64_t(s), uint64_t(task), 99});
      for (int16_t v : choose_condition(task, seq, length, instruct, rng)) p.condition.push_back(v);
      if (task != TaskKind::T2M && p.condition.empty()) continue;
      if (sources) {
        SplitMix64 same(seed, {uint64_t(s), uint64_t(task), 99});  // the draw choose_condition made
        // An m2t prompt's condition is the whole motion: no frames to mark.
        const std::vector<size_t> shown =
            task_answers_text(task) ? std::vector<size_t>() : condition_positions(task, length, instruct, same);
        sources->push_back({codes.motion[size_t(s)], codes.start[size_t(s)], int64_t(length) * codes.downsample,
                            frames_of_windows(shown, codes.downsample)});
      }
      p.seed_key = uint64_t(prompts.size());
      prompts.push_back(std::move(p));
      ++made;
    }
  }
  if (prompts.empty()) throw bad_input("no prompts could be made from split " + opts.split).file(codes_path);
  return prompts;
}

}  // namespace mg
