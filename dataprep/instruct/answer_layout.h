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
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/h5/instructions_file.h"
#include "dataprep/instruct/instruct_options.h"

namespace mg {

enum class AnswerLayout { Time, Reversed, KeysFirst };

// "time" | "reversed" | "keys_first" (sample.json's answer_order).
const char* layout_name(AnswerLayout layout);

// The layout of each task, from instruct.reversed_tasks and instruct.key_answer;
// mg::Error naming the field for an unknown task or a key task both reversed and
// keys_first.
class AnswerLayouts {
 public:
  AnswerLayouts() = default;
  explicit AnswerLayouts(const InstructOptions& options);
  AnswerLayout of(TaskKind task) const;
  bool any_keys_first() const { return keys_first_; }

 private:
  std::vector<TaskKind> reversed_;
  bool keys_first_ = false;
};

// The answer text of codes[0..count) in `layout`. `keys` (KeysFirst only): the sorted
// positions of the condition codes in the sequence.
std::string format_answer(const int16_t* codes, size_t count, AnswerLayout layout,
                          const std::vector<size_t>& keys = {});

}  // namespace mg
