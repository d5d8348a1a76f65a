// Micro-batches: right padding, the loss mask worked out by hand for both loss_on
// modes, truncation; and the summed loss against a full-logits cross-entropy computed
// independently from model.forward().
#include <gtest/gtest.h>

#include <algorithm>
#include <torch/torch.h>

#include "dataprep/tokenizer/tokenizer.h"
#include "tests/common/test_env.h"
#include "tests/trainer_finetune/tiny_run.h"
#include "trainer/finetune/micro_batch.h"
#include "trainer/llama/llama_model.h"

namespace mg {
namespace {

// Two examples: [1 10 11 | 20 21 2] (prompt_len 3) and [1 12 | 22 2] (prompt_len 2).
InstructionSplit two_examples() {
  InstructionSplit s;
  s.tokens = {1, 10, 11, 20, 21, 2, 1, 12, 22, 2};
  s.offsets = {0, 6, 10};
  s.prompt_len = {3, 2};
  s.task = {0, 1};
  s.motion = {0, 1};
  s.caption = {0, 1};
  return s;
}

std::vector<int64_t> row(const torch::Tensor& t, int64_t b) {
  torch::Tensor r = t[b].contiguous();
  return std::vector<int64_t>(r.data_ptr<int64_t>(), r.data_ptr<int64_t>() + r.numel());
}

TEST(MicroBatch, ResponseMaskRightPadding) {
  MicroBatch mb = make_micro_batch(two_examples(), {0, 1}, 512, LossOn::Response, torch::kCPU);
  EXPECT_EQ(row(mb.tokens, 0), (std::vector<int64_t>{1, 10, 11, 20, 21, 2}));
  EXPECT_EQ(row(mb.tokens, 1), (std::vector<int64_t>{1, 12, 22, 2, 0, 0}));
  EXPECT_EQ(row(mb.lengths.unsqueeze(0), 0), (std::vector<int64_t>{6, 4}));
  // Position t predicts token t+1; only response + EOS tokens count.
  EXPECT_EQ(row(mb.targets, 0), (std::vector<int64_t>{-1, -1, 20, 21, 2, -1}));
  EXPECT_EQ(row(mb.targets, 1), (std::vector<int64_t>{-1, 22, 2, -1, -1, -1}));
  EXPECT_EQ(mb.loss_tokens, 5);
  EXPECT_EQ(mb.real_tokens, 10);
}

TEST(MicroBatch, AllTokensMaskAndTruncation) {
  MicroBatch mb = make_micro_batch(two_examples(), {1, 0}, 5, LossOn::All, torch::kCPU);
  EXPECT_EQ(row(mb.tokens, 0), (std::vector<int64_t>{1, 12, 22, 2, 0}));
  EXPECT_EQ(row(mb.targets, 0), (std::vector<int64_t>{12, 22, 2, -1, -1}));
  // Example 0 cut to 5 tokens: [1 10 11 20 21], EOS lost.
  EXPECT_EQ(row(mb.tokens, 1), (std::vector<int64_t>{1, 10, 11, 20, 21}));
  EXPECT_EQ(row(mb.targets, 1), (std::vector<int64_t>{10, 11, 20, 21, -1}));
  EXPECT_EQ(mb.loss_tokens, 7);
}

// `copies` examples, each the tokens of `row` with `prompt_len` and `task`.
InstructionSplit repeated_rows(const std::vector<int32_t>& row, int32_t prompt_len, uint8_t task, int copies) {
  InstructionSplit s;
  for (int i = 0; i < copies; ++i) {
    s.offsets.push_back(int64_t(s.tokens.size()));
    s.tokens.insert(s.tokens.end(), row.begin(), row.end());
    s.prompt_len.push_back(prompt_len);
  }
  s.offsets.push_back(int64_t(s.tokens.size()));
  s.task.assign(size_t(copies), task);
  s.motion.assign(size_t(copies), 0);
  s.caption.assign(size_t(copies), 0);
  return s;
}

std::vector<int64_t> first_n(int n) {
  std::vector<int64_t> v(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) v[size_t(i)] = i;
  return v;
}

// finetune.answer_noise: only the answers' code tokens change in the input, to code
// tokens, never the prompt, a separator or EOS; the targets are the clean batch's; the
// same seed gives the same noise, and the share changed is what was asked for.
TEST(MicroBatch, AnswerNoiseTouchesOnlyAnswerCodeInputs) {
  // 40 copies of [1 10 11 | 20 30 21 30 22 2]: prompt_len 3, codes 20-22, 30 a separator.
  const InstructionSplit s = repeated_rows({1, 10, 11, 20, 30, 21, 30, 22, 2}, 3, 2, 40);
  const std::vector<int64_t> all = first_n(40);
  const MicroBatch clean = make_micro_batch(s, all, 512, LossOn::Response, torch::kCPU);
  const AnswerTraining noise{0.5, 1, {{20, 21, 22}}, -1, 7};
  const MicroBatch noisy = make_micro_batch(s, all, 512, LossOn::Response, torch::kCPU, &noise);
  EXPECT_TRUE(torch::equal(noisy.targets, clean.targets));
  EXPECT_EQ(noisy.loss_tokens, clean.loss_tokens);
  EXPECT_TRUE(torch::equal(noisy.tokens, make_micro_batch(s, all, 512, LossOn::Response, torch::kCPU, &noise).tokens));
  int changed = 0;
  for (int64_t b = 0; b < 40; ++b) {
    const std::vector<int64_t> a = row(noisy.tokens, b), c = row(clean.tokens, b);
    for (int64_t t = 0; t < 9; ++t) {
      if (t < 3 || c[t] == 30 || t == 8) {
        EXPECT_EQ(a[t], c[t]) << "row " << b << " position " << t;
      } else {
        EXPECT_TRUE(a[t] >= 20 && a[t] <= 22) << a[t];
        changed += a[t] != c[t];
      }
    }
  }
  // 120 code inputs, each redrawn with probability 0.5 and then different 2 times in 3.
  EXPECT_GT(changed, 120 / 5);
  EXPECT_LT(changed, 120 / 2);
  // A row's noise depends on its example, not on its batch: what ranks and micro-batches
  // split, they draw alike.
  const MicroBatch half = make_micro_batch(s, {39, 7}, 512, LossOn::Response, torch::kCPU, &noise);
  EXPECT_EQ(row(half.tokens, 0), row(noisy.tokens, 39));
  EXPECT_EQ(row(half.tokens, 1), row(noisy.tokens, 7));
  const AnswerTraining other{0.5, 1, {{20, 21, 22}}, -1, 8};
  EXPECT_FALSE(torch::equal(noisy.tokens, make_micro_batch(s, all, 512, LossOn::Response, torch::kCPU, &other).tokens));
  const AnswerTraining off{0.0, 1, {{20, 21, 22}}, -1, 7};
  EXPECT_TRUE(torch::equal(clean.tokens, make_micro_batch(s, all, 512, LossOn::Response, torch::kCPU, &off).tokens));
}

// A code token is redrawn within its form (bare codes 20-22, comma-led codes 40-42), and
// a keys_first answer's key list — its tokens before the ';' piece (9) — stays clean.
TEST(MicroBatch, AnswerNoiseKeepsFormsAndTheKeyList) {
  // 40 copies of [1 10 | 20 41 9 22 40 42 2]: prompt_len 2, the list "20 ,41" then ';'.
  const InstructionSplit s = repeated_rows({1, 10, 20, 41, 9, 22, 40, 42, 2}, 2, 3, 40);
  const std::vector<int64_t> all = first_n(40);
  const AnswerTraining noise{0.5, 1, {{20, 21, 22}, {40, 41, 42}}, 9, 3};
  const MicroBatch noisy = make_micro_batch(s, all, 512, LossOn::Response, torch::kCPU, &noise);
  int changed = 0;
  for (int64_t b = 0; b < 40; ++b) {
    const std::vector<int64_t> a = row(noisy.tokens, b);
    EXPECT_EQ(std::vector<int64_t>(a.begin(), a.begin() + 5), (std::vector<int64_t>{1, 10, 20, 41, 9})) << b;
    EXPECT_TRUE(a[5] >= 20 && a[5] <= 22) << a[5];
    EXPECT_TRUE(a[6] >= 40 && a[6] <= 42) << a[6];
    EXPECT_TRUE(a[7] >= 40 && a[7] <= 42) << a[7];
    EXPECT_EQ(a[8], 2);
    changed += (a[5] != 22) + (a[6] != 40) + (a[7] != 42);
  }
  EXPECT_GT(changed, 120 / 5);
  EXPECT_LT(changed, 120 / 2);
  // Without a list end (time-order answers) the list's codes are noised like the others.
  const AnswerTraining no_list{0.5, 1, {{20, 21, 22}, {40, 41, 42}}, -1, 3};
  const MicroBatch all_noisy = make_micro_batch(s, all, 512, LossOn::Response, torch::kCPU, &no_list);
  int list_changed = 0;
  for (int64_t b = 0; b < 40; ++b) {
    const std::vector<int64_t> a = row(all_noisy.tokens, b);
    list_changed += (a[2] != 20) + (a[3] != 41);
  }
  EXPECT_GT(list_changed, 0);
}

// clean_run_keys (keys_then_motion answers): the bare code that opens a later run — its
// key, after the second ';' — stays clean; the run's other codes and run 0 are noised.
TEST(MicroBatch, AnswerNoiseKeepsTheKeysThatOpenRuns) {
  // 40 copies of [1 10 | 20 41 9 22 40 9 20 42 2]: the list "20 ,41", run 0 "22 ,40",
  // run 1 "20 ,42" (its key 20 written out).
  const InstructionSplit s = repeated_rows({1, 10, 20, 41, 9, 22, 40, 9, 20, 42, 2}, 2, 3, 40);
  const std::vector<int64_t> all = first_n(40);
  int key_changed[2] = {0, 0}, run_changed = 0;
  for (bool clean : {true, false}) {
    const AnswerTraining noise{0.5, 1, {{20, 21, 22}, {40, 41, 42}}, 9, 3, clean};
    const MicroBatch noisy = make_micro_batch(s, all, 512, LossOn::Response, torch::kCPU, &noise);
    for (int64_t b = 0; b < 40; ++b) {
      const std::vector<int64_t> a = row(noisy.tokens, b);
      EXPECT_EQ(std::vector<int64_t>(a.begin(), a.begin() + 5), (std::vector<int64_t>{1, 10, 20, 41, 9})) << b;
      EXPECT_EQ(a[7], 9);
      EXPECT_TRUE(a[8] >= 20 && a[8] <= 22) << a[8];
      key_changed[clean] += a[8] != 20;
      if (clean) run_changed += (a[5] != 22) + (a[6] != 40) + (a[9] != 42);
    }
  }
  EXPECT_EQ(key_changed[1], 0);
  EXPECT_GT(key_changed[0], 40 / 5);
  EXPECT_GT(run_changed, 120 / 5);
}

// The code tokens of LLaMA's tokenizer are its ten digit pieces, one form.
TEST(MicroBatch, CodeTokensOfTheLlamaTokenizerAreItsDigits) {
  MG_REQUIRE_FIXTURES();
  const AnswerTraining noise = answer_training(test::fixture("llama/tokenizer.model"), 0.5, 1);
  ASSERT_EQ(noise.forms.size(), 1u);
  ASSERT_EQ(noise.forms[0].size(), 10u);
  const Tokenizer tokenizer(test::fixture("llama/tokenizer.model"));
  std::string digits;
  for (int64_t id : noise.forms[0]) digits += tokenizer.piece(int(id));
  std::sort(digits.begin(), digits.end());
  EXPECT_EQ(digits, "0123456789");
  EXPECT_EQ(noise.noise, 0.5);
  if (noise.list_end >= 0) {
    EXPECT_EQ(tokenizer.piece(int(noise.list_end)), ";");
  }
}

// The demo's tokenizer (code pieces with their comma, and ';'): two forms of one piece
// per code each, and the list end.
TEST(MicroBatch, CodeTokensOfTheDemoTokenizerComeInTwoForms) {
  test::TempDir dir;
  TokenizerTrainOptions o;
  o.whole_pieces = code_pieces(64);
  o.whole_pieces.push_back(";");
  o.vocab_size = 500;
  std::vector<std::string> text;
  for (int i = 0; i < 200; ++i) text.push_back("a person walks forward, turns and sits down number " + std::to_string(i));
  train_tokenizer(text, dir / "demo", o);
  const AnswerTraining noise = answer_training(dir / "demo.model", 0.5, 1);
  ASSERT_EQ(noise.forms.size(), 2u);
  const Tokenizer tokenizer(dir / "demo.model");
  std::vector<std::string> bare, comma;
  for (int64_t id : noise.forms[0]) bare.push_back(tokenizer.piece(int(id)));
  for (int64_t id : noise.forms[1]) comma.push_back(tokenizer.piece(int(id)));
  // Every code piece is there; BPE may have learned other digit pieces from the text.
  for (int c = 0; c < 64; ++c) {
    EXPECT_NE(std::find(bare.begin(), bare.end(), std::to_string(c)), bare.end()) << c;
    EXPECT_NE(std::find(comma.begin(), comma.end(), "," + std::to_string(c)), comma.end()) << c;
  }
  EXPECT_EQ(comma.size(), 64u);
  ASSERT_GE(noise.list_end, 0);
  EXPECT_EQ(tokenizer.piece(int(noise.list_end)), ";");
}

// The tiny test model with a rank-4 LoRA, in eval mode.
LoadedLlama tiny_lora_model(const test::TinySetup& setup) {
  ModelOptions m;
  LoraOptions lora;
  lora.rank = 4;
  LoadedLlama l = load_llama(setup.model_dir, m, &lora);
  l.model->eval();
  return l;
}

// key_list_weight w: the targets of a keys_first answer's list, its ';' included, count w
// times — the summed loss is the plain one plus (w - 1) times their cross-entropy, worked
// out here from the full logits; answers without a ';' are not weighted.
TEST(SummedTokenLoss, KeyListTargetsCountKeyListWeightTimes) {
  test::TempDir tmp;
  test::TinySetup setup = test::make_tiny_setup(tmp.path());
  LoadedLlama l = tiny_lora_model(setup);
  // [1 5 | 20 21 9 22 23 2] (list 20 21, ';' = 9) and [1 6 7 | 24 25 2] (no list).
  InstructionSplit s;
  s.tokens = {1, 5, 20, 21, 9, 22, 23, 2, 1, 6, 7, 24, 25, 2};
  s.offsets = {0, 8, 14};
  s.prompt_len = {2, 3};
  s.task = {3, 0};
  s.motion = {0, 1};
  s.caption = {0, 1};
  const AnswerTraining weighted{0.0, 3, {{20, 21, 22, 23, 24, 25}}, 9, 0};
  const MicroBatch plain = make_micro_batch(s, {0, 1}, 512, LossOn::Response, torch::kCPU);
  const MicroBatch mb = make_micro_batch(s, {0, 1}, 512, LossOn::Response, torch::kCPU, &weighted);
  EXPECT_TRUE(torch::equal(mb.tokens, plain.tokens));
  EXPECT_TRUE(torch::equal(mb.targets, plain.targets));
  // Row 0's list targets 20, 21, ';' sit at positions 1, 2, 3 (T = 8): two more counts each.
  EXPECT_EQ(mb.repeated, (std::vector<int64_t>{1, 1, 2, 2, 3, 3}));
  EXPECT_EQ(mb.loss_tokens, plain.loss_tokens + 6);
  torch::NoGradGuard g;
  torch::Tensor logp = torch::log_softmax(l.model->forward(mb.tokens, mb.lengths).to(torch::kFloat64), -1);
  double list = 0;
  for (int64_t t : {1, 2, 3}) list -= logp[0][t][s.tokens[size_t(t) + 1]].item<double>();
  const double base = summed_token_loss(*l.model, plain).item<double>();
  EXPECT_NEAR(summed_token_loss(*l.model, mb).item<double>(), base + 2 * list, 1e-4 * (base + 2 * list));
}

TEST(SummedTokenLoss, EqualsCrossEntropyOfTheFullLogits) {
  test::TempDir tmp;
  test::TinySetup setup = test::make_tiny_setup(tmp.path());
  LoadedLlama l = tiny_lora_model(setup);
  InstructionsFile f = read_instructions(setup.instructions);
  const InstructionSplit& train = f.splits.at("train");
  MicroBatch mb = make_micro_batch(train, {0, 1, 2}, 512, LossOn::Response, torch::kCPU);
  torch::NoGradGuard g;
  const double mine = summed_token_loss(*l.model, mb).item<double>();
  torch::Tensor logp = torch::log_softmax(l.model->forward(mb.tokens, mb.lengths).to(torch::kFloat64), -1);
  double want = 0;
  auto tgt = mb.targets.accessor<int64_t, 2>();
  for (int64_t b = 0; b < mb.targets.size(0); ++b)
    for (int64_t t = 0; t < mb.targets.size(1); ++t)
      if (tgt[b][t] >= 0) want -= logp[b][t][tgt[b][t]].item<double>();
  EXPECT_NEAR(mine, want, 1e-4 * std::fabs(want));
  EXPECT_GT(mb.loss_tokens, 0);
}

}  // namespace
}  // namespace mg
