// CodeGrammar: allowed token sets written out by hand on the LLaMA vocabulary (single
// digit pieces), and, on a BPE vocabulary with multi-digit pieces, checked at every
// state of random walks against an independent string-level rule: a text is a valid
// prefix iff its comma-separated parts are numbers without leading zeros, < codebook,
// at most max_codes of them, only the last one possibly empty or unfinished.
#include <gtest/gtest.h>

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
CodeGrammar::State feed(const Tokenizer& t, const CodeGrammar& g, const std::string& text) {
  CodeGrammar::State s;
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
  // LLaMA has the ten digits, "," and ",," (never allowed: two commas in a row).
  EXPECT_EQ(texts, with(digits_upto('9'), {",", ",,"}));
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
  TokenizerTrainOptions o;
  o.vocab_size = 120;
  o.split_digits = false;
  o.byte_fallback = false;
  train_tokenizer(corpus, dir / "multi", o);
  Tokenizer tok(dir / "multi.model");
  const int64_t codebook = 130, max_codes = 4;
  CodeGrammar g(tok, codebook, max_codes);
  size_t multi = 0;
  for (const auto& c : g.candidates()) multi += c.second.size() > 1;
  ASSERT_GE(multi, 5u) << "the BPE learnt too few multi-character pieces to test";

  std::mt19937 walk(11);
  int64_t states = 0;
  for (int w = 0; w < 60; ++w) {
    CodeGrammar::State s;
    std::string text;
    while (true) {
      std::set<int64_t> allowed;
      for (int64_t id : g.allowed(s)) allowed.insert(id);
      for (int id = 0; id < tok.vocab_size(); ++id) {
        const std::string p = tok.piece(id);
        bool expect;
        if (id == tok.eos_id()) expect = complete(text, codebook, max_codes);
        else if (p.empty() || p.find_first_not_of("0123456789,") != std::string::npos) expect = false;
        else expect = valid_prefix(text + p, codebook, max_codes);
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
    EXPECT_TRUE(complete(text, codebook, max_codes)) << text;
  }
  EXPECT_GT(states, 200);
}

}  // namespace
}  // namespace mg
