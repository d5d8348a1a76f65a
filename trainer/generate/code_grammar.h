#pragma once
// Constrained decoding of motion-code answers. The answer must read
// "c1,c2,...,cn" then EOS: decimal numbers without leading zeros, each < codebook_size,
// 1 <= n <= max_codes. For every tokenizer piece made only of digits and commas the
// grammar simulates the piece character by character, so any vocabulary works (LLaMA
// splits digits into single tokens; a BPE with multi-digit pieces is handled too).
#include <cstdint>
#include <string>
#include <vector>

namespace mg {

class Tokenizer;

class CodeGrammar {
 public:
  CodeGrammar(const Tokenizer& tokenizer, int64_t codebook_size, int64_t max_codes);

  // Parser state of one answer in progress.
  struct State {
    int64_t value = -1;   // the number being read (-1: at the start of a number)
    int64_t codes = 0;    // numbers completed (commas seen)
    bool done = false;    // EOS emitted
  };

  // Token ids allowed next (EOS included when the answer may end here).
  std::vector<int64_t> allowed(const State& s) const;
  // Advances `s` by token `id`; false (and `s` unchanged) if the token is not allowed.
  bool advance(State& s, int64_t id) const;
  int64_t eos_id() const { return eos_; }
  // Candidate tokens (pieces of digits and commas), for tests.
  const std::vector<std::pair<int64_t, std::string>>& candidates() const { return pieces_; }

 private:
  bool simulate(State& s, const std::string& text) const;
  std::vector<std::pair<int64_t, std::string>> pieces_;  // (id, text)
  int64_t eos_, codebook_size_, max_codes_;
};

}  // namespace mg
