#include "trainer/generate/code_grammar.h"

#include "core/error.h"
#include "dataprep/tokenizer/tokenizer.h"

namespace mg {

CodeGrammar::CodeGrammar(const Tokenizer& tok, int64_t codebook_size, int64_t max_codes)
    : eos_(tok.eos_id()), bos_(tok.bos_id()), vocab_(tok.vocab_size()), codebook_size_(codebook_size),
      max_codes_(max_codes) {
  if (codebook_size < 1 || max_codes < 1) throw internal_error("CodeGrammar: bad limits");
  for (int id = 0; id < tok.vocab_size(); ++id) {
    // The raw piece, not its decoding: "▁3" decodes to "3" at the start of a text but
    // inserts a space after "Response:", and byte pieces read "<0x33>".
    const std::string text = tok.piece(id);
    if (text.empty() || id == tok.eos_id() || id == tok.bos_id()) continue;
    bool ok = true, separator = false;
    for (char c : text) {
      ok = ok && ((c >= '0' && c <= '9') || c == ',' || c == ';');
      separator = separator || c == ';';
    }
    if (!ok) continue;
    pieces_.emplace_back(id, text);
    has_separator_ = has_separator_ || separator;
  }
  if (pieces_.empty())
    throw bad_input("the tokenizer has no digit or comma pieces: constrained decoding is impossible")
        .file(tok.path());
}

CodeGrammar::State CodeGrammar::start(AnswerLayout layout) {
  State s;
  s.layout = layout;
  return s;
}

namespace {

bool led(const CodeGrammar::State& s) { return s.layout == AnswerLayout::KeysThenMotion; }

// keys_then_motion: the codes the unopened runs need for their keys.
int64_t reserved(const CodeGrammar::State& s) { return led(s) && s.keys >= 0 ? s.keys + 1 - s.runs : 0; }

}  // namespace

bool CodeGrammar::simulate(State& s, const std::string& text) const {
  State t = s;
  for (char c : text) {
    if ((c == ',' || c == ';') && t.leading) {  // a run's key ends here, complete
      if (!t.lead.empty()) return false;
      t.leading = false;
    }
    if (c == ',') {
      if (t.value < 0 || t.codes + 1 + reserved(t) >= max_codes_) return false;  // room for one more
      if (led(t) && t.keys < 0) t.listed.push_back(t.value);
      ++t.codes;
      t.value = -1;
      t.after_separator = false;
      continue;
    }
    if (c == ';') {
      if (!has_key_list(t.layout)) return false;
      if (t.keys < 0) {  // the key list ends: it holds at least one code
        if (t.value < 0) return false;
        t.keys = ++t.codes;
        if (led(t)) {
          t.listed.push_back(t.value);
          t.codes = 0;
        }
      } else {           // another run: after a code or an empty run, while runs are missing
        if (!(t.value >= 0 || t.after_separator) || t.runs >= t.keys + 1) return false;
        if (t.value >= 0) ++t.codes;
      }
      ++t.runs;
      t.value = -1;
      t.after_separator = true;
      if (led(t) && t.runs >= 2) {
        t.leading = true;
        t.lead = std::to_string(t.listed[size_t(t.runs - 2)]);
      }
      continue;
    }
    const int d = c - '0';
    if (t.value == 0) return false;  // no leading zeros
    if (t.value < 0 && t.codes + reserved(t) >= max_codes_) return false;
    if (t.leading) {
      if (t.lead.empty() || t.lead[0] != c) return false;
      t.lead.erase(0, 1);
    }
    const int64_t next = t.value < 0 ? d : t.value * 10 + d;
    if (next >= codebook_size_) return false;
    t.value = next;
    t.after_separator = false;
  }
  s = t;
  return true;
}

bool CodeGrammar::may_end(const State& s) const {
  if (!has_key_list(s.layout)) return s.value >= 0;
  // After a code, or on an empty last run; never after a comma or inside a run's key.
  return s.keys >= 0 && s.runs == s.keys + 1 && (s.value >= 0 || s.after_separator) && s.lead.empty();
}

std::vector<int64_t> CodeGrammar::allowed(const State& s) const {
  std::vector<int64_t> ids;
  if (s.done) return ids;
  if (free_text(s)) {
    for (int64_t id = 0; id < vocab_; ++id)
      if (id != bos_) ids.push_back(id);
    return ids;
  }
  for (const auto& [id, text] : pieces_) {
    State t = s;
    if (simulate(t, text)) ids.push_back(id);
  }
  if (may_end(s)) ids.push_back(eos_);
  return ids;
}

bool CodeGrammar::advance(State& s, int64_t id) const {
  if (s.done) return false;
  if (free_text(s)) {
    if (id < 0 || id >= vocab_ || id == bos_) return false;
    s.done = id == eos_;
    return true;
  }
  if (id == eos_) {
    if (!may_end(s)) return false;
    if (s.value >= 0) s.codes += 1;
    s.done = true;
    return true;
  }
  for (const auto& [pid, text] : pieces_)
    if (pid == id) return simulate(s, text);
  return false;
}

}  // namespace mg
