// Caption metrics against values worked out by hand and against an independent Python
// oracle (caption_metrics_oracle.py): nltk's corpus_bleu (python3-nltk) for BLEU, and
// ROUGE-L / CIDEr-D written there from pycocoevalcap's definitions.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <fstream>
#include <random>

#include "core/error.h"
#include "core/json.h"
#include "tests/common/test_env.h"
#include "trainer/evaluate/caption_metrics.h"

namespace mg {
namespace {

using Refs = std::vector<std::vector<std::string>>;

CaptionScores oracle_scores(const std::vector<std::string>& cands, const Refs& refs) {
  test::TempDir dir;
  Json refs_json = Json::array();
  for (const auto& r : refs) refs_json.push_back(Json::array_of(r));
  Json corpus = Json::object();
  corpus["candidates"] = Json::array_of(cands);
  corpus["references"] = refs_json;
  std::ofstream(dir / "corpus.json") << corpus.dump();
  const auto r = test::run_command(test::python_exe() + " " + test::source_dir() +
                                   "/tests/trainer_evaluate/caption_metrics_oracle.py " + dir / "corpus.json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  if (r.exit_code != 0) return {};
  const Json out = Json::parse(r.output, "oracle output");
  CaptionScores s;
  s.bleu1 = out.at("bleu1").as_double();
  s.bleu4 = out.at("bleu4").as_double();
  s.rouge_l = out.at("rouge_l").as_double();
  s.cider = out.at("cider").as_double();
  return s;
}

// Within 1e-9 relative; nltk's BLEU-4 of an order without matches is below 1e-76 where
// ours is 0, hence the absolute floor.
void expect_same(const CaptionScores& ours, const CaptionScores& ref) {
  auto tol = [](double v) { return 1e-12 + 1e-9 * std::abs(v); };
  EXPECT_NEAR(ours.bleu1, ref.bleu1, tol(ref.bleu1));
  EXPECT_NEAR(ours.bleu4, ref.bleu4, tol(ref.bleu4));
  EXPECT_NEAR(ours.rouge_l, ref.rouge_l, tol(ref.rouge_l));
  EXPECT_NEAR(ours.cider, ref.cider, tol(ref.cider));
}

TEST(CaptionMetrics, TokensAreLowerCaseWordRuns) {
  using W = std::vector<std::string>;
  EXPECT_EQ(caption_tokens("A person's Walking, then 'jumps'!  3x--FAST''"),
            (W{"a", "person's", "walking", "then", "jumps", "3x", "fast"}));
  EXPECT_EQ(caption_tokens("caf\xc3\xa9 ok"), (W{"caf", "ok"}));  // a non-ASCII byte separates
  EXPECT_TRUE(caption_tokens(" ' '' .,! ").empty());
  EXPECT_TRUE(caption_tokens("").empty());
}

TEST(CaptionMetrics, BleuByHand) {
  // Item 1 "a a b" vs {"a b c d", "a c"}: a occurs at most once in a reference, so the
  // second a is clipped: 2 of 3 unigrams match. References 4 and 2 are both 1 from 3
  // words: the shorter, 2, counts. Item 2 "c d" vs {"c d e"}: 2 of 2, reference 3.
  // p1 = 4/5, c = 5, r = 2 + 3 = 5, BP = exp(1 - 5/5) = 1: BLEU-1 = 0.8 (ties to the
  // longer would give r = 7 and 0.8 exp(-0.4)). No 4-gram matches (neither candidate has
  // one): BLEU-4 = 0.
  auto s = score_captions({"a a b", "c d"}, {{"a b c d", "a c"}, {"c d e"}});
  EXPECT_DOUBLE_EQ(s.bleu1, 0.8);
  EXPECT_EQ(s.bleu4, 0.0);
  EXPECT_EQ(s.count, 2);
  // "a b c d e" vs {"a b c d f"}: p1..p4 = 4/5, 3/4, 2/3, 1/2, BP = 1:
  // BLEU-4 = (4/5 * 3/4 * 2/3 * 1/2)^(1/4) = 0.2^(1/4).
  s = score_captions({"a b c d e"}, {{"a b c d f"}});
  EXPECT_DOUBLE_EQ(s.bleu1, 0.8);
  EXPECT_DOUBLE_EQ(s.bleu4, std::pow(0.2, 0.25));
  // "a b c d" vs {"a b c d e f"}: every p_n = 1, BP = exp(1 - 6/4) = exp(-0.5).
  s = score_captions({"a b c d"}, {{"a b c d e f"}});
  EXPECT_DOUBLE_EQ(s.bleu1, std::exp(-0.5));
  EXPECT_DOUBLE_EQ(s.bleu4, std::exp(-0.5));
}

TEST(CaptionMetrics, RougeLByHand) {
  // Item 1 "a b c d" vs {"a c d e f", "b"}: LCS 3 ("a c d") gives P = 3/4, R = 3/5; LCS 1
  // gives P = 1/4, R = 1/1. Best P = 3/4 and best R = 1 come from different references:
  // F = (1 + 1.44) 3/4 1 / (1 + 1.44 3/4) = 1.83 / 2.08. Item 2, empty candidate: 0.
  const auto s = score_captions({"a b c d", ""}, {{"a c d e f", "b"}, {"a"}});
  EXPECT_DOUBLE_EQ(s.rouge_l, 1.83 / 2.08 / 2);
  // P = R gives F = P: "a b c d e" vs "a b c d f" has LCS 4 of 5.
  EXPECT_DOUBLE_EQ(score_captions({"a b c d e"}, {{"a b c d f"}}).rouge_l, 0.8);
}

TEST(CaptionMetrics, CiderDByHand) {
  // N = 2 items, references "a b" and "a c"; L = log 2. df(a) = 2, so a weighs
  // L - log 2 = 0; b, c, "a b", "a c" (df 1) and unseen n-grams (df 0 -> 1) weigh L per count.
  // Item 1 "a b b" vs "a b": unigrams cand (a 0, b 2L), ref (a 0, b L): min(2L, L) L / (2L L)
  // = 1/2 (the clipping). Bigrams cand ("a b" L, "b b" L), ref ("a b" L): L^2 / (sqrt2 L L)
  // = 1/sqrt2. Trigrams: the reference has none, 0. Lengths 3 and 2 words, so the
  // penalty is exp(-1^2 / (2 6^2)) = exp(-1/72). Score 10 exp(-1/72) (1/2 + 1/sqrt2) / 4.
  // Item 2 "c a" vs "a c": unigrams c L, a 0 on both sides: 1; bigrams "c a" vs "a c": 0;
  // equal lengths. Score 10 * 1/4 = 2.5. CIDEr-D = the mean of the two.
  const auto s = score_captions({"a b b", "c a"}, {{"a b"}, {"a c"}});
  const double item1 = 10 * std::exp(-1.0 / 72) * (0.5 + 1 / std::sqrt(2.0)) / 4;
  EXPECT_NEAR(s.cider, (item1 + 2.5) / 2, 1e-14);
  // One item: every n-gram has df = N, so every weight and CIDEr-D are 0.
  EXPECT_EQ(score_captions({"a b c"}, {{"a b c"}}).cider, 0.0);
}

TEST(CaptionMetrics, EmptyCandidatesScoreZero) {
  const auto s = score_captions({"", "?!"}, {{"a b"}, {"c"}});
  EXPECT_EQ(s.bleu1, 0.0);
  EXPECT_EQ(s.bleu4, 0.0);
  EXPECT_EQ(s.rouge_l, 0.0);
  EXPECT_EQ(s.cider, 0.0);
  EXPECT_EQ(s.count, 2);
}

TEST(CaptionMetrics, BadInputIsRejected) {
  EXPECT_NE(test::error_of([] { score_captions({}, {}); }).find("no captions"), std::string::npos);
  EXPECT_NE(test::error_of([] { score_captions({"a", "b"}, {{"a"}}); }).find("2 candidate captions but 1"),
            std::string::npos);
  const std::string none = test::error_of([] { score_captions({"a", "b"}, {{"a"}, {}}); });
  EXPECT_NE(none.find("row 1"), std::string::npos) << none;
  EXPECT_NE(none.find("no reference caption"), std::string::npos) << none;
  const std::string blank = test::error_of([] { score_captions({"a"}, {{"a", " .. "}}); });
  EXPECT_NE(blank.find("reference caption 1 of the item has no words"), std::string::npos) << blank;
}

// ~50 items over a 30-word vocabulary with case, punctuation and apostrophes for the
// tokeniser; candidates mostly edited copies of a reference, so 4-grams match.
void random_corpus(uint32_t seed, std::vector<std::string>& cands, Refs& refs) {
  static const std::vector<std::string> vocab = {
      "a",     "person", "walks", "forward", "then", "turns",    "left",  "right", "and",   "jumps",
      "runs",  "slowly", "the",   "arms",    "raises", "his",    "her",   "person's", "steps", "back",
      "sits",  "down",   "up",    "kicks",   "waves", "hand",    "circle", "in",    "twice", "quickly"};
  std::mt19937 rng(seed);
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  auto word = [&] { return vocab[size_t(uniform(0, int(vocab.size()) - 1))]; };
  auto sentence = [&](const std::vector<std::string>& words) {
    std::string s;
    for (size_t i = 0; i < words.size(); ++i) {
      std::string w = words[i];
      if (uniform(0, 9) == 0) w[0] = char(std::toupper(w[0]));
      if (uniform(0, 19) == 0) w = "'" + w + "'";
      s += (i ? (uniform(0, 7) == 0 ? ", " : " ") : "") + w;
    }
    return s + (uniform(0, 1) ? "." : "");
  };
  for (int i = 0; i < 50; ++i) {
    std::vector<std::vector<std::string>> item_refs(size_t(uniform(1, 4)));
    std::vector<std::string> texts;
    for (auto& r : item_refs) {
      for (int k = uniform(3, 12); k > 0; --k) r.push_back(word());
      texts.push_back(sentence(r));
    }
    std::vector<std::string> cand;
    const int kind = uniform(0, 19);
    if (kind < 12) {  // an edited reference
      for (const auto& w : item_refs[size_t(uniform(0, int(item_refs.size()) - 1))]) {
        const int edit = uniform(0, 9);
        if (edit == 0) continue;
        cand.push_back(edit == 1 ? word() : w);
        if (edit == 2) cand.push_back(word());
      }
    } else if (kind < 19) {
      for (int k = uniform(1, 12); k > 0; --k) cand.push_back(word());
    }
    cands.push_back(cand.empty() ? (kind % 2 ? "" : "!") : sentence(cand));
    refs.push_back(texts);
  }
}

TEST(CaptionMetrics, MatchesOracleOnRandomCorpora) {
  MG_REQUIRE_PYTHON("nltk");
  for (uint32_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::vector<std::string> cands;
    Refs refs;
    random_corpus(seed, cands, refs);
    const CaptionScores ours = score_captions(cands, refs);
    expect_same(ours, oracle_scores(cands, refs));
    // Not a comparison of zeros: every metric sees real overlap.
    EXPECT_GT(ours.bleu4, 0.1);
    EXPECT_GT(ours.cider, 0.5);
  }
}

TEST(CaptionMetrics, MatchesOracleOnEdgeCorpora) {
  MG_REQUIRE_PYTHON("nltk");
  const std::vector<std::pair<std::vector<std::string>, Refs>> corpora = {
      {{"a a b", "c d"}, {{"a b c d", "a c"}, {"c d e"}}},  // no 4-gram match
      {{"a b b", "c a"}, {{"a b"}, {"a c"}}},
      {{"", "x y"}, {{"a b"}, {"c"}}},                        // no match at all
      {{"a b c d e f g"}, {{"a b c", "a b c d e f g h i j k l"}}},  // longer than the closest
      {{"walks, then RUNS"}, {{"walks then runs"}}},           // one item
  };
  for (const auto& [cands, refs] : corpora) {
    SCOPED_TRACE(cands[0]);
    expect_same(score_captions(cands, refs), oracle_scores(cands, refs));
  }
}

}  // namespace
}  // namespace mg
