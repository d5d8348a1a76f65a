#pragma once
// Token sequence of one example (docs/method.md#token-sequences):
//   tokens     = [BOS] + encode(prompt + answer) + [EOS]   (one string, as the reference)
//   prompt_len = len([BOS] + encode(prompt))               (what generation feeds the model)
// SentencePiece may merge characters across the prompt/answer boundary, and then
// encode(prompt) is not a prefix of encode(prompt + answer). With LLaMA's tokenizer and
// our template ("### Response:" then digits, and digits never merge) it always is; for
// any other tokenizer the boundary is moved back to the longest common prefix, so the
// straddling token counts as answer (it is trained on when the prompt is masked), and
// the merge is reported.
#include <string>
#include <vector>

#include "dataprep/tokenizer/tokenizer.h"

namespace mg {

struct ExampleTokens {
  std::vector<int> tokens;
  int prompt_len = 0;
  bool boundary_merged = false;   // encode(prompt) was not a prefix
};

ExampleTokens tokenize_example(const Tokenizer& tokenizer, const std::string& prompt,
                               const std::string& answer);

}  // namespace mg
