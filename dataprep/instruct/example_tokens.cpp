#include "dataprep/instruct/example_tokens.h"

#include <algorithm>

namespace mg {

ExampleTokens tokenize_example(const Tokenizer& tokenizer, const std::string& prompt,
                               const std::string& answer) {
  const std::vector<int> body = tokenizer.encode(prompt + answer);
  const std::vector<int> head = tokenizer.encode(prompt);
  ExampleTokens t;
  t.tokens.reserve(body.size() + 2);
  t.tokens.push_back(tokenizer.bos_id());
  t.tokens.insert(t.tokens.end(), body.begin(), body.end());
  t.tokens.push_back(tokenizer.eos_id());
  const size_t n = std::min(head.size(), body.size());
  const size_t common = size_t(std::mismatch(head.begin(), head.begin() + n, body.begin()).first - head.begin());
  t.boundary_merged = common != head.size();
  t.prompt_len = 1 + int(common);
  return t;
}

}  // namespace mg
