#pragma once
// Constrained decoding of motion-code answers. The answer must read
// "c1,c2,...,cn" then EOS: decimal numbers without leading zeros, each < codebook_size,
// 1 <= n <= max_codes. A keys_first answer (dataprep/instruct/answer_layout.h) reads
// "k1,...,kK;s0;...;sK" then EOS: K >= 1 listed codes, then exactly K+1 runs, each
// empty or a code list, every number counted against max_codes. keys_then_motion reads
// the same fields, but each run after the first opens with its key: after the j-th
// ';' of the runs only key j's digits are allowed, so decoding writes the listed key and
// the model continues the motion from it; max_codes counts the motion's codes (each
// unopened run keeps room for its key), not the list. For every tokenizer
// piece made only of digits, commas and ';' the grammar simulates the piece character by
// character, so any vocabulary works (LLaMA splits digits into single tokens; a BPE with
// multi-digit pieces is handled too). A caption answer (m2t) is free text: every piece
// but BOS, until EOS.
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/instruct/answer_layout.h"

namespace mg {

class Tokenizer;

class CodeGrammar {
 public:
  CodeGrammar(const Tokenizer& tokenizer, int64_t codebook_size, int64_t max_codes);

  // Parser state of one answer in progress; start(layout) is the empty answer.
  struct State {
    int64_t value = -1;   // the number being read (-1: at the start of a number)
    int64_t codes = 0;    // numbers completed
    bool done = false;    // EOS emitted
    AnswerLayout layout = AnswerLayout::Time;
    int64_t keys = -1;    // key lists: codes listed before the first ';' (-1: still listing)
    int64_t runs = 0;     // key lists: runs opened by a ';'
    bool after_separator = false;  // key lists: the last character was ';'
    std::vector<int64_t> listed;   // keys_then_motion: the listed keys
    bool leading = false;          // keys_then_motion: the number being read is a run's key
    std::string lead;              // its digits still to come
  };
  static State start(AnswerLayout layout);
  // Whether `s` is a caption's (free text: no constraint but BOS).
  static bool free_text(const State& s) { return s.layout == AnswerLayout::Caption; }
  // Whether the vocabulary can spell a key-list answer (has a piece holding ';').
  bool can_spell_keys_first() const { return has_separator_; }

  // Token ids allowed next (EOS included when the answer may end here).
  std::vector<int64_t> allowed(const State& s) const;
  // Advances `s` by token `id`; false (and `s` unchanged) if the token is not allowed.
  bool advance(State& s, int64_t id) const;
  int64_t eos_id() const { return eos_; }
  int64_t bos_id() const { return bos_; }
  // Candidate tokens (pieces of digits and commas), for tests.
  const std::vector<std::pair<int64_t, std::string>>& candidates() const { return pieces_; }

 private:
  bool simulate(State& s, const std::string& text) const;
  bool may_end(const State& s) const;
  std::vector<std::pair<int64_t, std::string>> pieces_;  // (id, text)
  int64_t eos_, bos_, vocab_, codebook_size_, max_codes_;
  bool has_separator_ = false;
};

}  // namespace mg
