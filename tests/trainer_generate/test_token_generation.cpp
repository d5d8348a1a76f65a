// generate_tokens: the KV-cache path equals the no-cache baseline (the whole prefix
// re-run every step) token for token under greedy sampling, for a batch of prompts of
// different lengths, with and without the grammar (rows then finish at different
// steps); and a prompt's sampled answer does not depend on what it is batched with.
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

}  // namespace
}  // namespace mg
