#pragma once
// What answers the evaluation's prompts: the fine-tuned LLaMA (GeneratorAnswers), or in
// tests a stub that, say, copies the ground-truth codes, so the measurement itself can
// be checked against known answers.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "trainer/evaluate/eval_prompts.h"
#include "trainer/generate/generate.h"

namespace mg {

struct Answer {
  std::vector<int64_t> codes;  // the parsed codes (may be empty); m2t: the motion captioned
  bool parsed = false;         // the answer was a well-formed code list (m2t: a caption)
                               // ending in EOS
  std::string text;            // m2t: the caption ("" for the other tasks)
};

class AnswerSource {
 public:
  virtual ~AnswerSource() = default;
  // One answer per prompt, in order.
  virtual std::vector<Answer> answer(const std::vector<EvalPrompt>& prompts) = 0;
};

class GeneratorAnswers : public AnswerSource {
 public:
  explicit GeneratorAnswers(const MotionGenerator& generator) : generator_(generator) {}
  std::vector<Answer> answer(const std::vector<EvalPrompt>& prompts) override;

 private:
  const MotionGenerator& generator_;
};

}  // namespace mg
