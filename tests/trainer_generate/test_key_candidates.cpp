// generate.key_candidates: the ranking rule by hand, and on a tiny world that the kept
// answer is the best-scored of the sampled ones, that candidate 0 is the plain answer
// and that prompts of the other tasks are not touched.
#include <gtest/gtest.h>

#include "dataprep/instruct/instruct_options.h"
#include "tests/common/test_env.h"
#include "tests/trainer_generate/generate_test_util.h"
#include "trainer/generate/key_candidates.h"
#include "trainer/vqvae/decode.h"

namespace mg {
namespace {

TEST(KeyCandidates, RanksKeysPlacedThenParsedThenDistance) {
  // Most keys placed wins over a smaller distance; then a parsed answer; then the distance.
  EXPECT_EQ(best_key_candidate({{2, true, 0.1}, {3, false, 9.0}}), 1u);
  EXPECT_EQ(best_key_candidate({{3, false, 0.1}, {3, true, 9.0}}), 1u);
  EXPECT_EQ(best_key_candidate({{3, true, 2.0}, {3, true, 0.5}, {3, true, 1.0}}), 1u);
  // Ties keep the lowest index (candidate 0 is the plain answer).
  EXPECT_EQ(best_key_candidate({{3, true, 1.0}, {3, true, 1.0}}), 0u);
  EXPECT_EQ(best_key_candidate({{0, false, 0.0}}), 0u);
}

TEST(KeyCandidates, ScoreIsTheRoundTripAtTheKeysInOrder) {
  MG_REQUIRE_FIXTURES();
  test::TempDir tmp("keycand-score");
  test::TinyWorld w = test::make_tiny_world(tmp.path(), test::llama_tokenizer_path(), 16, 3);
  MotionDecoder dec(w.vqvae, w.vq, w.mean, w.std);
  const std::vector<int64_t> codes = {5, 40, 7, 40, 9, 12};
  const std::vector<double> d = dec.round_trip_distance(codes);
  // Keys 40 then 9: the first 40 (index 1), then the 9 after it (index 4).
  KeyCandidateScore s = score_key_candidate(codes, true, {40, 9}, dec);
  EXPECT_EQ(s.keys_placed, 2u);
  EXPECT_NEAR(s.distance, (d[1] + d[4]) / 2, 1e-12);
  // 9 then 40: 9 at index 4, no 40 after it — one key placed.
  s = score_key_candidate(codes, false, {9, 40}, dec);
  EXPECT_EQ(s.keys_placed, 1u);
  EXPECT_FALSE(s.parsed);
  EXPECT_NEAR(s.distance, d[4], 1e-12);
  EXPECT_EQ(score_key_candidate({}, false, {9}, dec).keys_placed, 0u);
}

TEST(KeyCandidates, KeepsTheBestScoredSampleAndLeavesOtherTasksAlone) {
  MG_REQUIRE_FIXTURES();
  test::TempDir tmp("keycand-gen");
  // keys_then_motion answers (the LLaMA tokenizer spells ';'), as the demo writes them.
  test::TinyWorld w = test::make_tiny_world(tmp.path(), test::llama_tokenizer_path(), 16, 7);
  GenerateJob job = test::tiny_job(w);
  InstructOptions layouts;
  layouts.key_answer = "keys_then_motion";
  job.layouts = AnswerLayouts(layouts);
  job.opts.max_new_tokens = 80;
  job.opts.max_codes = 8;
  job.opts.temperature = 1.0;
  // 5 prompts of each task. The random model lists keys of its own, not the prompt's; a
  // key of 0, a code its answers often hold, makes some candidates place it.
  std::vector<PromptSpec> prompts = test::mixed_prompts(25);
  for (PromptSpec& p : prompts)
    if (p.task == TaskKind::Key) p.condition = {0};
  const std::vector<SampleResult> plain = MotionGenerator(job).generate(prompts);
  job.opts.key_candidates = 6;
  const MotionGenerator generator(job);
  const std::vector<SampleResult> best = generator.generate(prompts);
  ASSERT_EQ(best.size(), plain.size());
  int moved = 0;
  for (size_t i = 0; i < prompts.size(); ++i) {
    SCOPED_TRACE(prompts[i].name);
    EXPECT_EQ(plain[i].candidates, 1);
    EXPECT_EQ(plain[i].candidate, 0);
    if (prompts[i].task != TaskKind::Key) {
      EXPECT_EQ(best[i].candidates, 1);
      EXPECT_EQ(best[i].answer, plain[i].answer);
      continue;
    }
    EXPECT_EQ(best[i].candidates, 6);
    ASSERT_GE(best[i].candidate, 0);
    ASSERT_LT(best[i].candidate, 6);
    if (best[i].candidate == 0) {
      EXPECT_EQ(best[i].answer, plain[i].answer);  // candidate 0 samples the prompt's own stream
      continue;
    }
    ++moved;
    // Another candidate replaced the plain answer only by scoring better than it.
    const auto& dec = generator.decoder();
    const KeyCandidateScore b = score_key_candidate(best[i].codes, best[i].strict_ok, prompts[i].condition, dec);
    const KeyCandidateScore p = score_key_candidate(plain[i].codes, plain[i].strict_ok, prompts[i].condition, dec);
    EXPECT_EQ(best_key_candidate({p, b}), 1u);
    ASSERT_FALSE(best[i].codes.empty());
    EXPECT_EQ(int64_t(best[i].features.size()), 4 * int64_t(best[i].codes.size()) * 263);
  }
  EXPECT_GE(moved, 1) << "with 6 candidates at temperature 1 some key prompt should keep another one";
}

}  // namespace
}  // namespace mg
