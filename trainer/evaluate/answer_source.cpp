#include "trainer/evaluate/answer_source.h"

namespace mg {

std::vector<Answer> GeneratorAnswers::answer(const std::vector<EvalPrompt>& prompts) {
  std::vector<PromptSpec> specs;
  for (const auto& p : prompts) specs.push_back(p.prompt);
  std::vector<Answer> out;
  // evaluate decodes every answer itself, stored ones too.
  for (SampleResult& r : generator_.generate(specs, Decoding::codes_only)) {
    const bool caption = task_answers_text(r.prompt.task);
    out.push_back({std::move(r.codes), r.strict_ok, caption ? std::move(r.answer) : std::string()});
  }
  return out;
}

}  // namespace mg
