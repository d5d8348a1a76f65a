#include "trainer/evaluate/eval_prompts.h"

#include "core/random.h"
#include "dataprep/instruct/conditions.h"

namespace mg {

namespace {
constexpr uint64_t kCaptionStream = 21, kConditionStream = 22, kSampleStream = 23;

EvalPrompt make_prompt(const std::vector<EvalItem>& items, size_t i, TaskKind task, int64_t rep,
                       int64_t generation, uint64_t seed, const InstructOptions& instruct) {
  const EvalItem& it = items[i];
  EvalPrompt p;
  p.item = i;
  p.caption = caption_of(it, seed, rep, i);
  if (task_has_caption(task)) p.prompt.text = it.captions[p.caption];
  p.prompt.task = task;
  p.prompt.name = "r" + std::to_string(rep) + "_g" + std::to_string(generation) + "_" + task_name(task) + "_" +
                  std::to_string(i);
  p.prompt.seed_key = eval_seed_key(rep, i, task, generation);
  if (task != TaskKind::T2M) {
    SplitMix64 rng(seed, {kConditionStream, uint64_t(rep), uint64_t(i), uint64_t(task)});
    for (size_t k : condition_positions(task, it.codes.size(), instruct, rng)) {
      p.condition_positions.push_back(int64_t(k));
      p.prompt.condition.push_back(it.codes[k]);
    }
  }
  return p;
}

}  // namespace

uint64_t eval_seed_key(int64_t rep, size_t item, TaskKind task, int64_t generation) {
  return seed_for(kSampleStream, {uint64_t(rep), uint64_t(item), uint64_t(task), uint64_t(generation)});
}

size_t caption_of(const EvalItem& item, uint64_t seed, int64_t rep, size_t index) {
  SplitMix64 rng(seed, {kCaptionStream, uint64_t(rep), uint64_t(index)});
  return size_t(rng.below(uint64_t(item.captions.size())));
}

std::vector<EvalPrompt> repeat_prompts(const std::vector<EvalItem>& items, const std::vector<TaskKind>& tasks,
                                       int64_t rep, uint64_t seed, const InstructOptions& instruct) {
  std::vector<EvalPrompt> out;
  for (size_t i = 0; i < items.size(); ++i) {
    out.push_back(make_prompt(items, i, TaskKind::T2M, rep, 0, seed, instruct));
    for (TaskKind t : tasks) out.push_back(make_prompt(items, i, t, rep, 0, seed, instruct));
  }
  return out;
}

std::vector<EvalPrompt> caption_prompts(const std::vector<EvalItem>& items, int64_t rep, uint64_t seed,
                                        const InstructOptions& instruct) {
  std::vector<EvalPrompt> out;
  for (size_t i = 0; i < items.size(); ++i) out.push_back(make_prompt(items, i, TaskKind::M2T, rep, 0, seed, instruct));
  return out;
}

std::vector<EvalPrompt> multimodality_prompts(const std::vector<EvalItem>& items, const std::vector<size_t>& chosen,
                                              TaskKind task, int64_t generations, uint64_t seed,
                                              const InstructOptions& instruct) {
  std::vector<EvalPrompt> out;
  for (size_t i : chosen)
    for (int64_t g = 1; g <= generations; ++g) out.push_back(make_prompt(items, i, task, 0, g, seed, instruct));
  return out;
}

}  // namespace mg
