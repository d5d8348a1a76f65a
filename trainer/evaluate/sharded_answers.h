#pragma once
// Evaluation under mpirun (docs/method.md#evaluation-on-several-ranks): every rank is
// handed the same prompts, answers prompt i when i % W == its rank, and gets every answer
// back in prompt order. A prompt's sampling stream depends on the prompt alone
// (PromptSpec::seed_key), so the answers, and the report computed from them, are those
// of one rank.
#include "trainer/evaluate/answer_source.h"

namespace mg {

class Communicator;

class ShardedAnswers : public AnswerSource {
 public:
  // `inner` answers this rank's share; every rank must call answer() with the same prompts.
  // When `inner` throws on any rank, answer() throws on every rank (run_agreed).
  ShardedAnswers(AnswerSource& inner, Communicator& comm) : inner_(inner), comm_(comm) {}
  std::vector<Answer> answer(const std::vector<EvalPrompt>& prompts) override;

 private:
  AnswerSource& inner_;
  Communicator& comm_;
};

}  // namespace mg
