// CodeGrammar: allowed token sets written out by hand on the LLaMA vocabulary (single
// digit pieces), and, on a BPE vocabulary with multi-digit pieces, checked at every
// state of random walks against an independent string-level rule: a text is a valid
// prefix iff its comma-separated parts are numbers without leading zeros, < codebook,
// at most max_codes of them, only the last one possibly empty or unfinished. The same
// for keys_first answers ("k1,..,kK;s0;..;sK") and keys_then_motion ones (each run
// after the first opening with its key), with rules of their own.
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>
#include <set>

#include "dataprep/tokenizer/tokenizer.h"
#include "tests/common/test_env.h"
#include "tests/trainer_generate/generate_test_util.h"
#include "trainer/generate/code_grammar.h"

namespace mg {
namespace {

using Pieces = std::set<std::string>;

int id_of(const Tokenizer& t, const std::string& piece) {
  for (int i = 0; i < t.vocab_size(); ++i)
    if (t.piece(i) == piece) return i;
  return -1;
}

Pieces allowed_pieces(const Tokenizer& t, const CodeGrammar& g, const CodeGrammar::State& s) {
  Pieces out;
  for (int64_t id : g.allowed(s)) out.insert(t.piece(int(id)));
  return out;
}

// State after feeding `text` one character piece at a time (LLaMA has single digits).
CodeGrammar::State feed(const Tokenizer& t, const CodeGrammar& g, const std::string& text,
                        CodeGrammar::State s = {}) {
  for (char c : text) EXPECT_TRUE(g.advance(s, id_of(t, std::string(1, c)))) << text << " at " << c;
  return s;
}

Pieces digits_upto(char last) {
  Pieces p;
  for (char c = '0'; c <= last; ++c) p.insert(std::string(1, c));
  return p;
}

Pieces with(Pieces p, std::initializer_list<const char*> more) {
  for (const char* m : more) p.insert(m);
  return p;
}

class LlamaGrammar : public ::testing::Test {
 protected:
  void SetUp() override {
    MG_REQUIRE_FIXTURES();
    tok_ = std::make_unique<Tokenizer>(test::llama_tokenizer_path());
  }
  std::unique_ptr<Tokenizer> tok_;
};

TEST_F(LlamaGrammar, CandidatesAreTheDigitAndCommaPieces) {
  CodeGrammar g(*tok_, 16, 3);
  Pieces texts;
  for (const auto& [id, text] : g.candidates()) {
    EXPECT_EQ(tok_->piece(int(id)), text);
    texts.insert(text);
  }
  // LLaMA has the ten digits, "," and ",," (never allowed: two commas in a row), and
  // ";", ";;", ";;;;" (keys_first answers only).
  EXPECT_EQ(texts, with(digits_upto('9'), {",", ",,", ";", ";;", ";;;;"}));
  EXPECT_TRUE(g.can_spell_keys_first());
}

TEST_F(LlamaGrammar, KeysFirstAllowedSetsByHand) {
  CodeGrammar g(*tok_, 16, 3);  // codes 0..15, at most 3 of them, keys and runs together
  const CodeGrammar::State start = CodeGrammar::start(AnswerLayout::KeysFirst);
  auto at = [&](const std::string& text) { return allowed_pieces(*tok_, g, feed(*tok_, g, text, start)); };
  const std::string eos = tok_->piece(tok_->eos_id());
  EXPECT_EQ(at(""), digits_upto('9'));                                  // a key first
  EXPECT_EQ(at("1"), with(digits_upto('5'), {",", ";", ";;"}));         // 1 key: two runs at most
  EXPECT_EQ(at("1;"), with(digits_upto('9'), {";"}));                   // run 0 empty or a code
  EXPECT_EQ(at("1;;"), with(digits_upto('9'), {eos.c_str()}));          // both runs open: may end
  EXPECT_EQ(at("1;3"), (Pieces{",", ";"}));
  EXPECT_EQ(at("1;3;4"), (Pieces{eos}));                                // a third code: no comma
  EXPECT_EQ(at("1;3,"), digits_upto('9'));                              // never ';' after a comma
  EXPECT_EQ(at("1,2;"), with(digits_upto('9'), {";", ";;"}));
  EXPECT_EQ(at("1,2;3"), (Pieces{";", ";;"}));                          // a third code: no comma
  EXPECT_EQ(at("1,2;3;"), (Pieces{";"}));                               // max_codes: runs stay empty
  EXPECT_EQ(at("1,2;3;;"), (Pieces{eos}));
  // A plain answer never takes ';'.
  EXPECT_EQ(allowed_pieces(*tok_, g, feed(*tok_, g, "1")), with(digits_upto('5'), {",", eos.c_str()}));
}

TEST_F(LlamaGrammar, KeysThenMotionAllowedSetsByHand) {
  CodeGrammar g(*tok_, 16, 3);  // codes 0..15, the motion at most 3 of them
  const CodeGrammar::State start = CodeGrammar::start(AnswerLayout::KeysThenMotion);
  auto at = [&](const std::string& text) { return allowed_pieces(*tok_, g, feed(*tok_, g, text, start)); };
  const std::string eos = tok_->piece(tok_->eos_id());
  EXPECT_EQ(at("12"), (Pieces{",", ";", ";;"}));                        // ";;": run 0 empty
  EXPECT_EQ(at("12;"), with(digits_upto('9'), {";"}));                  // run 0 empty or a code
  EXPECT_EQ(at("12;;"), (Pieces{"1"}));                                 // run 1 opens with key 12
  EXPECT_EQ(at("12;;1"), (Pieces{"2"}));                                // its digits only
  EXPECT_EQ(at("12;;12"), (Pieces{",", eos}));                          // not 120.., and no ';' left
  EXPECT_EQ(at("12;3,"), digits_upto('9'));
  EXPECT_EQ(at("12;3,4"), (Pieces{";"}));                               // room kept for the key: no comma
  EXPECT_EQ(at("12;3,4;12"), (Pieces{eos}));                            // 3 codes in the motion
  EXPECT_EQ(at("1,2;"), with(digits_upto('9'), {";"}));                 // ";;" would leave run 1 empty
  EXPECT_EQ(at("1,2;5"), (Pieces{";"}));                                // 5 then keys 1, 2: full
  EXPECT_EQ(at("1,2;5;"), (Pieces{"1"}));
  EXPECT_EQ(at("1,2;5;1"), (Pieces{";"}));                              // key 1, not 10..15; key 2's room
  EXPECT_EQ(at("1,2;5;1;"), (Pieces{"2"}));
  EXPECT_EQ(at("1,2;5;1;2"), (Pieces{eos}));
  EXPECT_EQ(at("1,2;;1"), (Pieces{",", ";"}));                          // key 1 complete, not 10..15
}

TEST_F(LlamaGrammar, AllowedSetsByHand) {
  CodeGrammar g(*tok_, 16, 3);  // codes 0..15, at most 3 of them
  const std::string eos = tok_->piece(tok_->eos_id());
  EXPECT_EQ(allowed_pieces(*tok_, g, {}), digits_upto('9'));              // no comma or EOS first
  EXPECT_EQ(allowed_pieces(*tok_, g, feed(*tok_, g, "1")), with(digits_upto('5'), {",", eos.c_str()}));
  EXPECT_EQ(allowed_pieces(*tok_, g, feed(*tok_, g, "0")), (Pieces{",", eos}));   // no leading zero
  EXPECT_EQ(allowed_pieces(*tok_, g, feed(*tok_, g, "2")), (Pieces{",", eos}));   // 20.. >= 16
  EXPECT_EQ(allowed_pieces(*tok_, g, feed(*tok_, g, "15")), (Pieces{",", eos}));
  EXPECT_EQ(allowed_pieces(*tok_, g, feed(*tok_, g, "1,")), digits_upto('9'));   // number after comma
  // Third code: no comma any more (max_codes), digits only while < 16.
  EXPECT_EQ(allowed_pieces(*tok_, g, feed(*tok_, g, "4,0,1")), with(digits_upto('5'), {eos.c_str()}));
  EXPECT_EQ(allowed_pieces(*tok_, g, feed(*tok_, g, "4,0,7")), (Pieces{eos}));
}

TEST_F(LlamaGrammar, AdvanceRejectsWithoutChangingTheState) {
  CodeGrammar g(*tok_, 16, 3);
  CodeGrammar::State s = feed(*tok_, g, "1");
  const CodeGrammar::State before = s;
  int tried = 0;
  for (const char* bad : {"6", "▁1", "▁3", "<0x33>", "<0x2C>", "▁", "a", "<s>", ",,"}) {
    const int id = id_of(*tok_, bad);
    if (id < 0) continue;  // not every spelling is a LLaMA piece
    ++tried;
    EXPECT_FALSE(g.advance(s, id)) << bad;
    EXPECT_EQ(s.value, before.value);
    EXPECT_EQ(s.codes, before.codes);
    EXPECT_FALSE(s.done);
  }
  EXPECT_GE(tried, 7);
  CodeGrammar::State start;
  EXPECT_FALSE(g.advance(start, tok_->eos_id()));  // EOS only after a number
  EXPECT_FALSE(g.advance(start, id_of(*tok_, ",")));
  ASSERT_TRUE(g.advance(s, tok_->eos_id()));
  EXPECT_TRUE(s.done);
  EXPECT_EQ(s.codes, 1);
  EXPECT_TRUE(g.allowed(s).empty());
  EXPECT_FALSE(g.advance(s, id_of(*tok_, "1")));
}

// A caption (m2t) is free text: every piece but BOS, words and digits alike, until EOS.
TEST_F(LlamaGrammar, CaptionsAllowEveryPieceButBos) {
  CodeGrammar g(*tok_, 16, 3);
  CodeGrammar::State s = CodeGrammar::start(AnswerLayout::Caption);
  EXPECT_TRUE(CodeGrammar::free_text(s));
  EXPECT_FALSE(CodeGrammar::free_text(CodeGrammar::start(AnswerLayout::Time)));
  const std::vector<int64_t> ids = g.allowed(s);
  EXPECT_EQ(int64_t(ids.size()), tok_->vocab_size() - 1);
  EXPECT_EQ(std::find(ids.begin(), ids.end(), tok_->bos_id()), ids.end());
  for (const char* piece : {"▁a", "▁person", "7", ",", "<0x33>"}) EXPECT_TRUE(g.advance(s, id_of(*tok_, piece))) << piece;
  EXPECT_FALSE(g.advance(s, tok_->bos_id()));
  EXPECT_FALSE(s.done);
  ASSERT_TRUE(g.advance(s, tok_->eos_id()));
  EXPECT_TRUE(s.done);
  EXPECT_TRUE(g.allowed(s).empty());
}

TEST_F(LlamaGrammar, NoRawOrBytePieceIsEverAllowed) {
  CodeGrammar g(*tok_, 300, 4);
  std::set<int64_t> seen;
  for (const char* prefix : {"", "2", "29", "3", "0", "1,", "1,2,3", "1,2,3,29"})
    for (int64_t id : g.allowed(feed(*tok_, g, prefix))) seen.insert(id);
  for (int64_t id : seen) {
    const std::string p = tok_->piece(int(id));
    if (id == tok_->eos_id()) continue;
    EXPECT_EQ(p.find_first_not_of("0123456789,"), std::string::npos) << "allowed piece '" << p << "'";
  }
  EXPECT_EQ(seen.size(), 12u);  // ten digits, comma, EOS
}

// The independent rule described at the top of the file.
bool valid_prefix(const std::string& s, int64_t codebook, int64_t max_codes) {
  std::vector<std::string> parts(1);
  for (char c : s) {
    if (c == ',') parts.emplace_back();
    else parts.back() += c;
  }
  if (int64_t(parts.size()) > max_codes) return false;
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string& p = parts[i];
    if (p.empty()) {
      if (i + 1 < parts.size()) return false;
      continue;
    }
    if (p.size() > 1 && p[0] == '0') return false;
    if (p.size() > 6 || std::stoll(p) >= codebook) return false;
  }
  return true;
}

bool complete(const std::string& s, int64_t codebook, int64_t max_codes) {
  return !s.empty() && s.back() != ',' && valid_prefix(s, codebook, max_codes);
}

// A BPE on `corpus` with digits not split, so that it learns pieces of several digits
// (and of the separators between them).
Tokenizer train_whole_number_bpe(const std::vector<std::string>& corpus, const std::string& prefix, int vocab) {
  TokenizerTrainOptions o;
  o.vocab_size = vocab;
  o.split_digits = false;
  o.byte_fallback = false;
  train_tokenizer(corpus, prefix, o);
  return Tokenizer(prefix + ".model");
}

// 60 random walks through the grammar from `start`: at every state the allowed set is
// exactly the pieces of `alphabet` that keep the text a prefix by `prefix_ok`, plus EOS
// when `complete_ok`; every walk ends complete.
void walk_against_rule(const Tokenizer& tok, const CodeGrammar& g, const CodeGrammar::State& start,
                       const std::string& alphabet, const std::function<bool(const std::string&)>& prefix_ok,
                       const std::function<bool(const std::string&)>& complete_ok) {
  std::mt19937 walk(11);
  int64_t states = 0;
  for (int w = 0; w < 60; ++w) {
    CodeGrammar::State s = start;
    std::string text;
    while (true) {
      std::set<int64_t> allowed;
      for (int64_t id : g.allowed(s)) allowed.insert(id);
      for (int id = 0; id < tok.vocab_size(); ++id) {
        const std::string p = tok.piece(id);
        bool expect;
        if (id == tok.eos_id()) expect = complete_ok(text);
        else if (p.empty() || p.find_first_not_of(alphabet) != std::string::npos) expect = false;
        else expect = prefix_ok(text + p);
        ASSERT_EQ(allowed.count(id) == 1, expect) << "after '" << text << "' piece '" << p << "'";
      }
      ++states;
      ASSERT_FALSE(allowed.empty()) << "dead end after '" << text << "'";
      auto it = allowed.begin();
      std::advance(it, walk() % allowed.size());
      ASSERT_TRUE(g.advance(s, *it));
      if (*it == tok.eos_id()) break;
      text += tok.piece(int(*it));
    }
    EXPECT_TRUE(complete_ok(text)) << text;
  }
  EXPECT_GT(states, 200);
}

TEST(BpeGrammar, MultiDigitPiecesFollowTheStringRule) {
  test::TempDir dir;
  // Code lists only, digits not split: BPE learns multi-digit pieces ("12", "130", ...).
  std::vector<std::string> corpus;
  std::mt19937 rng(3);
  for (int i = 0; i < 400; ++i) {
    std::string line;
    for (int k = 0; k < 6; ++k) line += (k ? "," : "") + std::to_string(rng() % 40 + (k % 2) * 100);
    corpus.push_back(line);
  }
  const Tokenizer tok = train_whole_number_bpe(corpus, dir / "multi", 120);
  const int64_t codebook = 130, max_codes = 4;
  CodeGrammar g(tok, codebook, max_codes);
  size_t multi = 0;
  for (const auto& c : g.candidates()) multi += c.second.size() > 1;
  ASSERT_GE(multi, 5u) << "the BPE learnt too few multi-character pieces to test";

  walk_against_rule(tok, g, {}, "0123456789,", [&](const std::string& t) { return valid_prefix(t, codebook, max_codes); },
                    [&](const std::string& t) { return complete(t, codebook, max_codes); });
}

// The fields of `s` between the `sep` characters (one more than there are of them).
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> fields(1);
  for (char c : s) {
    if (c == sep) fields.emplace_back();
    else fields.back() += c;
  }
  return fields;
}

// keys_first: ';'-fields; the first a complete non-empty list (the K keys) once a ';'
// follows it, at most K+1 fields after it, each complete or empty but the last, which may
// be unfinished; every number, and a comma's promise of one, counted against max_codes.
bool keys_first_prefix(const std::string& s, int64_t codebook, int64_t max_codes) {
  const std::vector<std::string> fields = split(s, ';');
  if (fields.size() == 1) return valid_prefix(s, codebook, max_codes);
  int64_t numbers = 0, keys = 0;
  for (size_t f = 0; f < fields.size(); ++f) {
    const std::string& t = fields[f];
    const bool last = f + 1 == fields.size();
    if (t.empty()) {
      if (f == 0) return false;
      continue;
    }
    if (!last && t.back() == ',') return false;
    const int64_t parts = 1 + int64_t(std::count(t.begin(), t.end(), ','));
    if (!valid_prefix(t, codebook, parts)) return false;
    numbers += parts;
    if (f == 0) keys = parts;
  }
  return numbers <= max_codes && int64_t(fields.size()) - 1 <= keys + 1;
}

bool keys_first_complete(const std::string& s, int64_t codebook, int64_t max_codes) {
  if (!keys_first_prefix(s, codebook, max_codes) || s.empty() || s.back() == ',') return false;
  const int64_t separators = std::count(s.begin(), s.end(), ';');
  const std::string keys = s.substr(0, s.find(';'));
  return separators >= 1 && separators == 1 + int64_t(std::count(keys.begin(), keys.end(), ',')) + 1;
}

// 400 key-list answers in `layout` (1 to 3 keys, runs of 0 to 2 codes), digits not
// split, so that BPE learns pieces across ',' and ';'; the grammar on that vocabulary
// follows the string rule at every state of the walks.
void walk_key_list_bpe(AnswerLayout layout, unsigned seed, const std::function<bool(const std::string&)>& prefix_ok,
                       const std::function<bool(const std::string&)>& complete_ok) {
  test::TempDir dir;
  const bool led = layout == AnswerLayout::KeysThenMotion;
  std::vector<std::string> corpus;
  std::mt19937 rng(seed);
  for (int i = 0; i < 400; ++i) {
    const int keys = 1 + int(rng() % 3);
    std::vector<unsigned> key_codes;
    std::string line;
    for (int k = 0; k < keys; ++k) {
      key_codes.push_back(rng() % 40);
      line += (k ? "," : "") + std::to_string(key_codes.back());
    }
    for (int r = 0; r <= keys; ++r) {
      line += ";";
      const bool opened = led && r > 0;  // the run opens with its key
      if (opened) line += std::to_string(key_codes[size_t(r - 1)]);
      const int n = int(rng() % 3);
      for (int k = 0; k < n; ++k) line += (k || opened ? "," : "") + std::to_string(rng() % 40 + 100 * (k % 2));
    }
    corpus.push_back(line);
  }
  const Tokenizer tok = train_whole_number_bpe(corpus, dir / "keys", 140);
  CodeGrammar g(tok, 130, 6);
  ASSERT_TRUE(g.can_spell_keys_first());
  size_t mixed = 0;
  for (const auto& c : g.candidates()) mixed += c.second.size() > 1 && c.second.find(';') != std::string::npos;
  ASSERT_GE(mixed, 3u) << "the BPE learnt too few pieces holding ';' to test";
  walk_against_rule(tok, g, CodeGrammar::start(layout), "0123456789,;", prefix_ok, complete_ok);
}

TEST(BpeGrammar, KeysFirstPiecesFollowTheirStringRule) {
  walk_key_list_bpe(AnswerLayout::KeysFirst, 5, [](const std::string& t) { return keys_first_prefix(t, 130, 6); },
                    [](const std::string& t) { return keys_first_complete(t, 130, 6); });
}

// keys_then_motion: as keys_first, but a run after the first is empty only while just
// opened, its first number is (a prefix of, while unfinished) its key, and max_codes
// counts the runs' numbers and a key for each run not yet complete, not the list.
bool keys_then_motion_prefix(const std::string& s, int64_t codebook, int64_t max_codes) {
  const std::vector<std::string> fields = split(s, ';');
  if (fields.size() == 1) return valid_prefix(s, codebook, max_codes);
  const std::string& list = fields[0];
  if (list.empty() || list.back() == ',') return false;
  const std::vector<std::string> keys = split(list, ',');
  const int64_t K = int64_t(keys.size());
  if (K > max_codes || !valid_prefix(list, codebook, K)) return false;
  const int64_t runs = int64_t(fields.size()) - 1;
  if (runs > K + 1) return false;
  int64_t numbers = K + 1 - runs;  // the keys of the runs not yet opened
  for (size_t f = 1; f < fields.size(); ++f) {
    const std::string& t = fields[f];
    const bool last = f + 1 == fields.size();
    if (t.empty()) {
      if (f >= 2 && !last) return false;
      numbers += f >= 2;  // a run just opened holds its key to come
      continue;
    }
    if (!last && t.back() == ',') return false;
    const int64_t parts = 1 + int64_t(std::count(t.begin(), t.end(), ','));
    if (!valid_prefix(t, codebook, parts)) return false;
    numbers += parts;
    if (f >= 2) {
      const std::string first = t.substr(0, t.find(','));
      const std::string& key = keys[f - 2];
      const bool finished = !last || t.find(',') != std::string::npos;
      if (finished ? first != key : key.compare(0, first.size(), first) != 0) return false;
    }
  }
  return numbers <= max_codes;
}

bool keys_then_motion_complete(const std::string& s, int64_t codebook, int64_t max_codes) {
  if (!keys_then_motion_prefix(s, codebook, max_codes) || s.empty() || s.back() == ',') return false;
  const std::string list = s.substr(0, s.find(';'));
  const int64_t K = 1 + int64_t(std::count(list.begin(), list.end(), ','));
  if (int64_t(std::count(s.begin(), s.end(), ';')) != K + 1) return false;
  const std::string last_run = s.substr(s.rfind(';') + 1);
  const std::string last_key = list.substr(list.rfind(',') == std::string::npos ? 0 : list.rfind(',') + 1);
  return last_run.substr(0, last_run.find(',')) == last_key;
}

TEST(BpeGrammar, KeysThenMotionPiecesFollowTheirStringRule) {
  walk_key_list_bpe(AnswerLayout::KeysThenMotion, 7,
                    [](const std::string& t) { return keys_then_motion_prefix(t, 130, 6); },
                    [](const std::string& t) { return keys_then_motion_complete(t, 130, 6); });
}

}  // namespace
}  // namespace mg
