#pragma once
// The text of an instruction example, exactly as the reference writes it
// (docs/method.md#prompt-template): per-task instruction sentences, the input
// "{caption}<Motion Token>{codes}</Motion Token>", the Alpaca template, and the answer
// (codes as comma-separated decimals). Changing any byte here changes what the model
// learns: bump kTemplateVersion.
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/h5/instructions_file.h"
#include "dataprep/instruct/answer_layout.h"

namespace mg {

inline constexpr int kTemplateVersion = 1;

// The instruction sentence of a task.
const std::string& task_instruction(TaskKind task);

// "315,91,406": decimal numbers joined by ',' without spaces.
std::string format_codes(const int16_t* codes, size_t count);
inline std::string format_codes(const std::vector<int16_t>& codes) {
  return format_codes(codes.data(), codes.size());
}

// The input field: the caption alone for t2m, otherwise the caption directly followed
// by "<Motion Token>" + the condition codes + "</Motion Token>"; the tasks without a
// caption (m2t, *_notext) have the codes part alone.
std::string task_input(TaskKind task, const std::string& caption,
                       const std::vector<int16_t>& condition);

// The Alpaca prompt, ending in "### Response:" with nothing after it. An empty input
// selects the template without the "### Input:" block (generation without --input).
std::string render_prompt(const std::string& instruction, const std::string& input);

// Prompt and answer of one example; the training text is prompt + answer. The answer
// lists codes[0..count) in `layout` (docs/method.md#answer-layouts); `keys` are the
// condition's positions, which KeysFirst needs. An m2t answer is the caption itself.
struct RenderedExample {
  std::string prompt, answer;
};
RenderedExample render_example(TaskKind task, const std::string& caption,
                               const std::vector<int16_t>& condition,
                               const int16_t* codes, size_t count,
                               AnswerLayout layout = AnswerLayout::Time,
                               const std::vector<size_t>& keys = {});

}  // namespace mg
