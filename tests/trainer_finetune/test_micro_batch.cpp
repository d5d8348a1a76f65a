// Micro-batches: right padding, the loss mask worked out by hand for both loss_on
// modes, truncation; and the summed loss against a full-logits cross-entropy computed
// independently from model.forward().
#include <gtest/gtest.h>
#include <torch/torch.h>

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

TEST(SummedTokenLoss, EqualsCrossEntropyOfTheFullLogits) {
  test::TempDir tmp;
  test::TinySetup setup = test::make_tiny_setup(tmp.path());
  ModelOptions m;
  LoraOptions lora;
  lora.rank = 4;
  LoadedLlama l = load_llama(setup.model_dir, m, &lora);
  l.model->eval();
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
