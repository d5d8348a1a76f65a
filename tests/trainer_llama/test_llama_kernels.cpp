// The training and decoding kernels against plain libtorch: the chunked head loss
// (value and gradients) and the small-batch decode GEMV.
#include <ATen/Parallel.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/trainer_llama/llama_test_util.h"
#include "trainer/llama/decode_gemv.h"

namespace mg::test {
namespace {

// Summed cross-entropy through the materialised logits: the definition token_loss must meet.
torch::Tensor reference_loss(LlamaModel& m, const torch::Tensor& hidden, const torch::Tensor& targets) {
  return torch::nn::functional::cross_entropy(
      m.lm_head(hidden), targets, torch::nn::functional::CrossEntropyFuncOptions().reduction(torch::kSum));
}

class HeadLossTest : public ::testing::TestWithParam<std::tuple<std::string, int64_t>> {};

// Loss and every LoRA gradient equal the materialised-logits path, for chunkings that
// split the rows unevenly (10 rows in chunks of 3), one chunk (0 = default) and tied heads.
TEST_P(HeadLossTest, EqualsCrossEntropyThroughLogits) {
  const auto [dtype, chunk] = GetParam();
  TempDir tmp("head_loss");
  for (bool tied : {false, true}) {
    write_random_llama(tmp / "m", tiny_config(true, tied), 5, DType::F32);
    LoraOptions lo;
    lo.dropout = 0.0;
    lo.rank = 4;
    LoadedLlama m = load_llama(tmp / "m", fp_options(dtype), &lo);
    randomize_lora_b(*m.model, 3);
    auto [tokens, lengths] = pad_batch(token_rows({6, 5}, 97, 8));
    torch::Tensor targets = torch::randint(0, 97, {10}, torch::kInt64);
    auto grads = [&](bool fused) {
      for (auto& [n, p] : m.model->lora_parameters()) p.mutable_grad() = torch::Tensor();
      torch::Tensor h = m.model->forward_hidden(tokens, lengths).reshape({-1, 48}).narrow(0, 1, 10);
      torch::Tensor loss = fused ? m.model->token_loss(h, targets, chunk) : reference_loss(*m.model, h, targets);
      (loss * 0.7).backward();  // a non-unit upstream gradient must scale the saved one
      std::vector<torch::Tensor> g{loss.detach()};
      for (auto& [n, p] : m.model->lora_parameters()) g.push_back(p.grad().clone());
      return g;
    };
    const auto fused = grads(true), plain = grads(false);
    const double tol = dtype == "float64" ? 1e-12 : 2e-5;
    ASSERT_EQ(fused.size(), plain.size());
    EXPECT_LT(rel_err(fused[0], plain[0]), tol) << "loss, tied " << tied;
    for (size_t i = 1; i < fused.size(); ++i) {
      ASSERT_GT(plain[i].abs().max().item<double>(), 0) << "gradient " << i << " is zero: the test would be vacuous";
      EXPECT_LT(rel_err(fused[i], plain[i]), tol) << "gradient " << i << ", tied " << tied;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Chunks, HeadLossTest,
                         ::testing::Combine(::testing::Values("float32", "float64"), ::testing::Values(3, 0)));

TEST(HeadLoss, WithoutGradientAndBadTargets) {
  TempDir tmp("head_loss_nograd");
  write_random_llama(tmp / "m", tiny_config(false, false), 6, DType::F32);
  LoadedLlama m = load_llama(tmp / "m", fp_options(), nullptr);
  torch::NoGradGuard g;
  torch::Tensor h = torch::randn({7, 32});
  torch::Tensor t = torch::randint(0, 97, {7}, torch::kInt64);
  EXPECT_LT(rel_err(m.model->token_loss(h, t, 2), reference_loss(*m.model, h, t)), 2e-6);
  EXPECT_THROW(m.model->token_loss(h, torch::full({7}, 97, torch::kInt64)), Error);
  EXPECT_THROW(m.model->token_loss(h, t.narrow(0, 0, 6)), Error);
  EXPECT_THROW(m.model->token_loss(torch::randn({7, 31}), t), Error);
}

// Every row count the decode path takes, widths that are and are not multiples of the
// 16-float vector step, and column counts that split unevenly over threads.
TEST(DecodeGemv, MatchesMatmul) {
  torch::manual_seed(2);
  for (int64_t M = 1; M <= kDecodeGemvMaxRows; ++M)
    for (int64_t K : {1, 15, 16, 33, 512})
      for (int64_t N : {1, 7, 64, 130}) {
        torch::Tensor x = torch::randn({M, K}), w = torch::randn({N, K});
        torch::Tensor y = torch::empty({M, N});
        decode_gemv(x.data_ptr<float>(), M, K, w.data_ptr<float>(), N, y.data_ptr<float>());
        torch::Tensor ref = torch::mm(x.to(torch::kFloat64), w.to(torch::kFloat64).t());
        EXPECT_LT(rel_err(y, ref), 1e-5) << M << "x" << K << " by " << N << "x" << K;
      }
  // Weights large enough to be split over two threads (unevenly), and the same bits as on one.
  const int saved = at::get_num_threads();
  for (int64_t M : {int64_t(1), kDecodeGemvMaxRows}) {
    torch::Tensor x = torch::randn({M, 512}), w = torch::randn({4099, 512});
    torch::Tensor y1 = torch::empty({M, 4099}), y2 = torch::empty({M, 4099});
    at::set_num_threads(1);
    decode_gemv(x.data_ptr<float>(), M, 512, w.data_ptr<float>(), 4099, y1.data_ptr<float>());
    at::set_num_threads(2);
    decode_gemv(x.data_ptr<float>(), M, 512, w.data_ptr<float>(), 4099, y2.data_ptr<float>());
    EXPECT_TRUE(torch::equal(y1, y2)) << M;
    EXPECT_LT(rel_err(y2, torch::mm(x.to(torch::kFloat64), w.to(torch::kFloat64).t())), 1e-5) << M;
  }
  at::set_num_threads(saved);
}

// frozen_linear takes the GEMV only outside autograd; with a gradient to track it must
// fall back to torch::linear (and so produce one).
TEST(DecodeGemv, FrozenLinearKeepsAutograd) {
  torch::Tensor w = torch::randn({9, 5});
  torch::Tensor x = torch::randn({2, 5}, torch::requires_grad());
  torch::Tensor y = frozen_linear(x, w);
  ASSERT_TRUE(y.requires_grad());
  y.sum().backward();
  EXPECT_LT(rel_err(x.grad(), w.sum(0).expand({2, 5})), 1e-6);
  torch::NoGradGuard g;
  torch::Tensor x3 = torch::randn({1, 3, 5});  // (..., in) shapes keep their leading dims
  EXPECT_EQ(frozen_linear(x3, w).sizes(), (std::vector<int64_t>{1, 3, 9}));
  EXPECT_LT(rel_err(frozen_linear(x3, w), torch::linear(x3, w)), 1e-6);
}

}  // namespace
}  // namespace mg::test
