#include "dataprep/instruct/prompt_template.h"

#include "core/error.h"

namespace mg {

const std::string& task_instruction(TaskKind task) {
  static const std::string base =
      "Generate a sequence of motion tokens matching the following human motion description";
  static const std::string t2m = base + ".";
  static const std::string init = base + " given the initial token.";
  static const std::string last = base + " given the last token.";
  static const std::string key = base + " given several key tokens.";
  static const std::string inbetween = base + " given the initial and last tokens.";
  static const std::string predict = base + " given its first tokens.";
  static const std::string m2t = "Generate a description of the human motion given by the following motion tokens.";
  static const std::string untexted = "Generate the whole sequence of motion tokens of a human motion";
  static const std::string predict_notext = untexted + " given its first tokens.";
  static const std::string inbetween_notext = untexted + " given its initial and last tokens.";
  switch (task) {
    case TaskKind::T2M: return t2m;
    case TaskKind::Init: return init;
    case TaskKind::Last: return last;
    case TaskKind::Key: return key;
    case TaskKind::Inbetween: return inbetween;
    case TaskKind::M2T: return m2t;
    case TaskKind::Predict: return predict;
    case TaskKind::PredictNoText: return predict_notext;
    case TaskKind::InbetweenNoText: return inbetween_notext;
  }
  throw internal_error("task_instruction: unknown task " + std::to_string(int(task)));
}

std::string format_codes(const int16_t* codes, size_t count) {
  std::string s;
  s.reserve(count * 4);
  for (size_t i = 0; i < count; ++i) {
    if (i) s += ',';
    s += std::to_string(codes[i]);
  }
  return s;
}

std::string task_input(TaskKind task, const std::string& caption,
                       const std::vector<int16_t>& condition) {
  if (task == TaskKind::T2M) return caption;
  const std::string codes = "<Motion Token>" + format_codes(condition) + "</Motion Token>";
  return task_has_caption(task) ? caption + codes : codes;
}

std::string render_prompt(const std::string& instruction, const std::string& input) {
  if (input.empty())
    return "Below is an instruction that describes a task. Write a response that "
           "appropriately completes the request.\n\n### Instruction:\n" +
           instruction + "\n\n### Response:";
  return "Below is an instruction that describes a task, paired with an input that provides "
         "further context. Write a response that appropriately completes the request.\n\n"
         "### Instruction:\n" +
         instruction + "\n\n### Input:\n" + input + "\n\n### Response:";
}

RenderedExample render_example(TaskKind task, const std::string& caption,
                               const std::vector<int16_t>& condition,
                               const int16_t* codes, size_t count, AnswerLayout layout,
                               const std::vector<size_t>& keys) {
  return {render_prompt(task_instruction(task), task_input(task, caption, condition)),
          task_answers_text(task) ? caption : format_answer(codes, count, layout, keys)};
}

}  // namespace mg
