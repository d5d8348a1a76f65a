#pragma once
// The prompts of one evaluation repeat: for every item the text-only prompt (t2m) and
// one prompt per pose task with the same caption, its condition drawn from the item's
// codes as `instruct` draws it. Every random choice (the caption, the key positions, the
// sampling stream) is keyed by (seed, repeat, item, task), never by the order or the
// process that handles a prompt.
#include <cstdint>
#include <vector>

#include "dataprep/instruct/instruct_options.h"
#include "trainer/evaluate/evaluate_items.h"
#include "trainer/generate/generate.h"

namespace mg {

struct EvalPrompt {
  PromptSpec prompt;
  size_t item = 0;                      // index into the items
  size_t caption = 0;                   // index into the item's captions
  std::vector<int64_t> condition_positions;  // where the condition's codes sit in the item's codes
};

// The caption an item is described by in repeat `rep`.
size_t caption_of(const EvalItem& item, uint64_t seed, int64_t rep, size_t index);

// items x (1 + tasks) prompts, item-major: [t2m, tasks[0], tasks[1], ...] per item.
std::vector<EvalPrompt> repeat_prompts(const std::vector<EvalItem>& items, const std::vector<TaskKind>& tasks,
                                       int64_t rep, uint64_t seed, const InstructOptions& instruct);

// The m2t prompts of repeat `rep`: one per item, the item's codes to caption.
std::vector<EvalPrompt> caption_prompts(const std::vector<EvalItem>& items, int64_t rep, uint64_t seed,
                                        const InstructOptions& instruct);

// `generations` prompts per item of `chosen` for MultiModality: the same caption and
// condition each time (repeat 0's), distinct sampling streams.
std::vector<EvalPrompt> multimodality_prompts(const std::vector<EvalItem>& items, const std::vector<size_t>& chosen,
                                              TaskKind task, int64_t generations, uint64_t seed,
                                              const InstructOptions& instruct);

// The sampling key of (repeat, item, task, generation).
uint64_t eval_seed_key(int64_t rep, size_t item, TaskKind task, int64_t generation);

}  // namespace mg
