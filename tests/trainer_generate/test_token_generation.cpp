// generate_tokens: the KV-cache path equals the no-cache baseline (the whole prefix
// re-run every step) token for token under greedy sampling, for a batch of prompts of
// different lengths, with and without the grammar (rows then finish at different
// steps); a prompt's sampled answer does not depend on what it is batched with; and with
// continuous batching (fewer slots than prompts, a finished row's slot refilled at once)
// every answer is the one the prompt gets alone, in fewer steps than static batching;
// per-prompt token limits.
#include <gtest/gtest.h>

#include <set>

#include "dataprep/instruct/prompt_template.h"
#include "dataprep/tokenizer/tokenizer.h"
#include "tests/common/test_env.h"
#include "tests/trainer_generate/generate_test_util.h"
#include "trainer/generate/token_generator.h"
#include "trainer/llama/llama_model.h"

namespace mg {
namespace {

class TokenGeneration : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (test::fixtures_dir().empty()) return;
    tmp_ = new test::TempDir("gen-tokens");
    world_ = new test::TinyWorld(test::make_tiny_world(tmp_->path(), test::llama_tokenizer_path(), 16, 3));
  }
  static void TearDownTestSuite() {
    delete world_;
    delete tmp_;
    world_ = nullptr;
    tmp_ = nullptr;
  }
  void SetUp() override {
    MG_REQUIRE_FIXTURES();
    tok_ = std::make_unique<Tokenizer>(world_->tokenizer);
    ModelOptions mo;
    mo.compute_dtype = "float64";  // so that cache/no-cache rounding cannot flip an argmax
    lm_ = load_llama(world_->model_dir, mo, nullptr);
    lm_.model->eval();
  }

  // Plain sampling at temperature 1 (no top-k), at most 24 tokens, EOS ends an answer:
  // under a grammar of 1 to 6 codes the answers differ in length.
  TokenGenerationOptions plain_sampling() const {
    TokenGenerationOptions opt;
    opt.sampling = {1.0, 0, 1.0};
    opt.max_new_tokens = 24;
    opt.eos_id = tok_->eos_id();
    return opt;
  }

  // BOS + the Alpaca prompt of a caption: lengths differ with the caption and task.
  std::vector<std::vector<int64_t>> prompts() const {
    const std::vector<std::pair<TaskKind, std::string>> spec = {
        {TaskKind::T2M, "a person walks."},
        {TaskKind::Init, "someone slowly turns around twice and then sits down on the floor."},
        {TaskKind::T2M, "a man jumps forward, lands, and waves with both hands above his head."},
        {TaskKind::Key, "kick."}};
    std::vector<std::vector<int64_t>> out;
    for (const auto& [task, text] : spec) {
      std::vector<int16_t> cond;
      if (task != TaskKind::T2M) cond = {12, 7, 250};
      std::vector<int64_t> row = {tok_->bos_id()};
      for (int t : tok_->encode(render_prompt(task_instruction(task), task_input(task, text, cond)))) row.push_back(t);
      out.push_back(row);
    }
    return out;
  }

  static test::TempDir* tmp_;
  static test::TinyWorld* world_;
  std::unique_ptr<Tokenizer> tok_;
  LoadedLlama lm_;
};
test::TempDir* TokenGeneration::tmp_ = nullptr;
test::TinyWorld* TokenGeneration::world_ = nullptr;

TEST_F(TokenGeneration, CacheEqualsRecomputingThePrefixGreedy) {
  auto rows = prompts();
  std::set<size_t> lengths;
  for (const auto& r : rows) lengths.insert(r.size());
  ASSERT_EQ(lengths.size(), rows.size()) << "prompts should differ in length";
  const std::vector<uint64_t> seeds = {1, 2, 3, 4};
  CodeGrammar grammar(*tok_, test::kTinyCodebook, 2);
  for (const CodeGrammar* g : std::vector<const CodeGrammar*>{nullptr, &grammar}) {
    TokenGenerationOptions opt;
    opt.sampling.temperature = 0;
    opt.max_new_tokens = g ? 12 : 20;
    opt.eos_id = tok_->eos_id();
    opt.use_cache = true;
    auto cached = generate_tokens(*lm_.model, rows, seeds, opt, g);
    opt.use_cache = false;
    auto baseline = generate_tokens(*lm_.model, rows, seeds, opt, g);
    ASSERT_EQ(cached.size(), rows.size());
    for (size_t i = 0; i < rows.size(); ++i) {
      EXPECT_EQ(cached[i].tokens, baseline[i].tokens) << "row " << i << (g ? " (grammar)" : "");
      EXPECT_EQ(cached[i].ended, baseline[i].ended) << "row " << i;
      EXPECT_FALSE(cached[i].tokens.empty());
      if (!g) {
        EXPECT_LE(int64_t(cached[i].tokens.size()) + (cached[i].ended ? 1 : 0), opt.max_new_tokens);
      } else {
        // Two codes of at most three digits and a comma, then EOS is the only choice.
        EXPECT_TRUE(cached[i].ended) << "row " << i;
        EXPECT_LE(cached[i].tokens.size(), 7u);
      }
    }
  }
}

TEST_F(TokenGeneration, SampledAnswerIsIndependentOfTheBatch) {
  auto rows = prompts();
  const std::vector<uint64_t> seeds = {101, 202, 303, 404};
  CodeGrammar grammar(*tok_, test::kTinyCodebook, 5);
  TokenGenerationOptions opt;
  opt.sampling = {0.8, 200, 0.95};
  opt.max_new_tokens = 16;
  opt.eos_id = tok_->eos_id();
  auto batch = generate_tokens(*lm_.model, rows, seeds, opt, &grammar);
  for (size_t i = 0; i < rows.size(); ++i) {
    auto alone = generate_tokens(*lm_.model, {rows[i]}, {seeds[i]}, opt, &grammar);
    EXPECT_EQ(alone[0].tokens, batch[i].tokens) << "row " << i;
    EXPECT_EQ(alone[0].ended, batch[i].ended) << "row " << i;
  }
  auto again = generate_tokens(*lm_.model, rows, seeds, opt, &grammar);
  for (size_t i = 0; i < rows.size(); ++i) EXPECT_EQ(again[i].tokens, batch[i].tokens);
  auto reseeded = generate_tokens(*lm_.model, rows, {1, 2, 3, 4}, opt, &grammar);
  bool any_differs = false;
  for (size_t i = 0; i < rows.size(); ++i) any_differs |= reseeded[i].tokens != batch[i].tokens;
  EXPECT_TRUE(any_differs);
}

TEST_F(TokenGeneration, ContinuousBatchingGivesEachPromptItsOwnAnswerInFewerSteps) {
  // 12 prompts whose answers end at different steps: the grammar allows 1 to 6 codes and
  // plain sampling at temperature 1 picks different lengths.
  std::vector<std::vector<int64_t>> rows;
  std::vector<uint64_t> seeds;
  const auto base = prompts();
  for (int k = 0; k < 12; ++k) {
    rows.push_back(base[size_t(k) % base.size()]);
    seeds.push_back(uint64_t(1000 + 7 * k));
  }
  CodeGrammar grammar(*tok_, test::kTinyCodebook, 6);
  TokenGenerationOptions opt = plain_sampling();
  std::vector<GeneratedTokens> alone;
  std::set<size_t> lengths;
  for (size_t i = 0; i < rows.size(); ++i) {
    alone.push_back(generate_tokens(*lm_.model, {rows[i]}, {seeds[i]}, opt, &grammar)[0]);
    lengths.insert(alone.back().tokens.size());
  }
  ASSERT_GE(lengths.size(), 3u) << "the answers should differ in length";
  for (bool cache : {true, false}) {
    opt.use_cache = cache;
    opt.slots = 3;
    GenerationStats cont, stat;
    opt.continuous = true;
    const auto c = generate_tokens(*lm_.model, rows, seeds, opt, &grammar, &cont);
    opt.continuous = false;
    const auto s = generate_tokens(*lm_.model, rows, seeds, opt, &grammar, &stat);
    for (size_t i = 0; i < rows.size(); ++i) {
      EXPECT_EQ(c[i].tokens, alone[i].tokens) << "row " << i << (cache ? "" : " (no cache)");
      EXPECT_EQ(c[i].ended, alone[i].ended) << "row " << i;
      EXPECT_EQ(s[i].tokens, alone[i].tokens) << "row " << i << " (static)";
    }
    // Both draw one token per answer token and EOS; continuous needs fewer steps for it.
    int64_t draws = 0;
    for (const auto& a : alone) draws += int64_t(a.tokens.size()) + (a.ended ? 1 : 0);
    EXPECT_EQ(cont.row_steps, draws);
    EXPECT_EQ(stat.row_steps, draws);
    EXPECT_EQ(cont.slots, 3);
    EXPECT_LT(cont.steps, stat.steps);
    EXPECT_GE(cont.steps, (draws + 2) / 3);
  }
  // Per-prompt limits: each answer stops at its own, with the prefix it has unlimited.
  opt.use_cache = true;
  opt.continuous = true;
  opt.eos_id = -1;
  opt.max_new_tokens = 9;
  const auto free_run = generate_tokens(*lm_.model, rows, seeds, opt, nullptr);
  for (size_t i = 0; i < rows.size(); ++i) opt.max_new_tokens_of.push_back(1 + int64_t(i % 5) * 2);
  const auto limited = generate_tokens(*lm_.model, rows, seeds, opt, nullptr);
  for (size_t i = 0; i < rows.size(); ++i) {
    const size_t limit = size_t(opt.max_new_tokens_of[i]);
    ASSERT_EQ(limited[i].tokens.size(), limit) << "row " << i;
    EXPECT_FALSE(limited[i].ended);
    EXPECT_TRUE(std::equal(limited[i].tokens.begin(), limited[i].tokens.end(), free_run[i].tokens.begin()))
        << "row " << i;
  }
}

TEST_F(TokenGeneration, APromptRepeatedInARowIsPrefilledOnceAndAnsweredAsAlone) {
  // Key candidates and MultiModality repeat a prompt with other seeds: consecutive twins
  // admitted into freed slots copy the prefill before them instead of computing it.
  std::vector<std::vector<int64_t>> rows;
  std::vector<uint64_t> seeds;
  const auto base = prompts();
  for (int k = 0; k < 16; ++k) {
    rows.push_back(base[size_t(k / 4) % base.size()]);
    seeds.push_back(uint64_t(500 + 3 * k));
  }
  CodeGrammar grammar(*tok_, test::kTinyCodebook, 6);
  TokenGenerationOptions opt = plain_sampling();
  opt.slots = 3;
  GenerationStats stats;
  const auto batched = generate_tokens(*lm_.model, rows, seeds, opt, &grammar, &stats);
  EXPECT_GT(stats.copied_prefills, 0);
  EXPECT_LT(stats.copied_prefills, 16 - 3);
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto alone = generate_tokens(*lm_.model, {rows[i]}, {seeds[i]}, opt, &grammar)[0];
    EXPECT_EQ(batched[i].tokens, alone.tokens) << "row " << i;
    EXPECT_EQ(batched[i].ended, alone.ended) << "row " << i;
  }
}

}  // namespace
}  // namespace mg
