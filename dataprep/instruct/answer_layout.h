#pragma once
// How an answer lists its codes (docs/method.md#answer-layouts). The model learns one
// factorisation of the same motion; generate and evaluate turn every answer back into
// time order as soon as it is parsed, so nothing after the parser sees the layout.
//   time        c_0,c_1,...,c_{L-1}: the reference's, every task by default
//   reversed    c_{L-1},...,c_0 (instruct.reversed_tasks): a `last` condition comes first
//   keys_first  (instruct.key_answer: keys_first, the key task only) the key codes, then
//               the K+1 runs of codes around them, each after a ';':
//               k_1,...,k_K;s_0;s_1;...;s_K with s_0 the codes before k_1, s_j those
//               between k_j and k_{j+1}, s_K those after k_K (a run may be empty); the
//               motion is s_0,k_1,s_1,...,k_K,s_K. The model copies its condition first,
//               as for init, and places each key by where it ends a run.
//   keys_then_motion  (instruct.key_answer: keys_then_motion) the key codes, then the
//               motion in time order with a ';' in place of the comma before each key:
//               k_1,...,k_K;s_0;k_1,s_1;...;k_K,s_K. As keys_first, but each run after
//               the first opens with its key written out, so the codes that follow a key
//               are generated from it (decoding writes the key there: code_grammar.h).
//   caption     (m2t) free text, the caption: no codes, decoded without the code grammar.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/h5/instructions_file.h"
#include "dataprep/instruct/instruct_options.h"

namespace mg {

enum class AnswerLayout { Time, Reversed, KeysFirst, KeysThenMotion, Caption };

// Whether `layout` lists the keys first (keys_first, keys_then_motion): ';'-separated.
inline bool has_key_list(AnswerLayout layout) {
  return layout == AnswerLayout::KeysFirst || layout == AnswerLayout::KeysThenMotion;
}

// "time" | "reversed" | "keys_first" | "keys_then_motion" | "caption" (sample.json's
// answer_order).
const char* layout_name(AnswerLayout layout);

// The layout of each task, from instruct.reversed_tasks and instruct.key_answer;
// mg::Error naming the field for an unknown task, a reversed m2t (its answer is a
// caption), or a key task both reversed and keys_first or keys_then_motion.
class AnswerLayouts {
 public:
  AnswerLayouts() = default;
  explicit AnswerLayouts(const InstructOptions& options);
  AnswerLayout of(TaskKind task) const;
  // Whether the key answers list their keys first (keys_first, keys_then_motion): their
  // ';' must be a piece of the tokenizer.
  bool any_key_list() const { return has_key_list(key_); }

 private:
  std::vector<TaskKind> reversed_;
  AnswerLayout key_ = AnswerLayout::Time;  // the key task's, unless reversed
};

// The answer text of codes[0..count) in `layout` (not caption). `keys` (the key-list
// layouts): the sorted positions of the condition codes in the sequence.
std::string format_answer(const int16_t* codes, size_t count, AnswerLayout layout,
                          const std::vector<size_t>& keys = {});

}  // namespace mg
