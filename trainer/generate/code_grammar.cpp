#include "trainer/generate/code_grammar.h"

#include "core/error.h"
#include "dataprep/tokenizer/tokenizer.h"

namespace mg {

CodeGrammar::CodeGrammar(const Tokenizer& tok, int64_t codebook_size, int64_t max_codes)
    : eos_(tok.eos_id()), codebook_size_(codebook_size), max_codes_(max_codes) {
  if (codebook_size < 1 || max_codes < 1) throw internal_error("CodeGrammar: bad limits");
  for (int id = 0; id < tok.vocab_size(); ++id) {
    // The raw piece, not its decoding: "▁3" decodes to "3" at the start of a text but
    // inserts a space after "Response:", and byte pieces read "<0x33>".
    const std::string text = tok.piece(id);
    if (text.empty() || id == tok.eos_id() || id == tok.bos_id()) continue;
    bool ok = true;
    for (char c : text) ok = ok && ((c >= '0' && c <= '9') || c == ',');
    if (ok) pieces_.emplace_back(id, text);
  }
  if (pieces_.empty())
    throw bad_input("the tokenizer has no digit or comma pieces: constrained decoding is impossible")
        .file(tok.path());
}

bool CodeGrammar::simulate(State& s, const std::string& text) const {
  State t = s;
  for (char c : text) {
    if (c == ',') {
      if (t.value < 0 || t.codes + 1 >= max_codes_) return false;  // room for one more
      ++t.codes;
      t.value = -1;
      continue;
    }
    const int d = c - '0';
    if (t.value == 0) return false;  // no leading zeros
    const int64_t next = t.value < 0 ? d : t.value * 10 + d;
    if (next >= codebook_size_) return false;
    t.value = next;
  }
  s = t;
  return true;
}

std::vector<int64_t> CodeGrammar::allowed(const State& s) const {
  std::vector<int64_t> ids;
  if (s.done) return ids;
  for (const auto& [id, text] : pieces_) {
    State t = s;
    if (simulate(t, text)) ids.push_back(id);
  }
  if (s.value >= 0) ids.push_back(eos_);
  return ids;
}

bool CodeGrammar::advance(State& s, int64_t id) const {
  if (s.done) return false;
  if (id == eos_) {
    if (s.value < 0) return false;
    s.codes += 1;
    s.done = true;
    return true;
  }
  for (const auto& [pid, text] : pieces_)
    if (pid == id) return simulate(s, text);
  return false;
}

}  // namespace mg
