// The draws reproduced without dispatch against torch's own ops: train_dropout against
// torch::dropout (the same output bits, the same gradient, the same generator state
// afterwards, from any position of the engine's 624-word cycle, for sizes across its
// refills and the kernel's blocks); draw_categorical against torch::multinomial.
#include <ATen/CPUGeneratorImpl.h>
#include <ATen/Context.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "trainer/runtime/torch_draws.h"

namespace mg::test {
namespace {

struct Draws {
  torch::Tensor out, grad, after;
};

// Seeds the default generator, draws `offset` uniforms (to start mid-cycle), applies
// `dropout` to a fixed x and back-propagates a fixed gradient, then draws 700 more.
template <typename F>
Draws run(F dropout, torch::IntArrayRef shape, int64_t offset, double p) {
  torch::manual_seed(99);
  torch::Tensor x = torch::randn(shape).requires_grad_();
  torch::manual_seed(2024);
  if (offset > 0) torch::rand({offset});
  torch::Tensor y = dropout(x, p);
  y.backward(torch::arange(y.numel(), torch::kFloat32).sin().reshape(y.sizes()));
  return {y.detach(), x.grad().clone(), torch::rand({700})};
}

Draws with_torch(torch::IntArrayRef shape, int64_t offset, double p) {
  return run([](const torch::Tensor& x, double q) { return torch::dropout(x, q, true); }, shape, offset, p);
}
Draws with_ours(torch::IntArrayRef shape, int64_t offset, double p) {
  return run([](const torch::Tensor& x, double q) { return train_dropout(x, q); }, shape, offset, p);
}

void expect_same(const Draws& a, const Draws& b) {
  EXPECT_TRUE(torch::equal(a.out, b.out));
  EXPECT_TRUE(torch::equal(a.grad, b.grad));
  EXPECT_TRUE(torch::equal(a.after, b.after)) << "the generator was left in another state";
}

TEST(TorchDraws, AreReproducedWhereTorchDrawsFromTheMersenneTwister) {
  EXPECT_EQ(exact_torch_draws(torch::zeros({2})), !at::hasMKL());
  EXPECT_FALSE(exact_torch_draws(torch::zeros({2}, torch::kFloat64)));
}

TEST(TrainDropout, EqualsTorchBitForBitAcrossRefillsAndBlocks) {
  // 312 elements = 624 words: exactly one cycle; 2048 = one block; 6151 crosses blocks.
  const std::vector<int64_t> sizes = {1, 5, 311, 312, 313, 1000, 2048, 2049, 6151, 100003};
  const std::vector<int64_t> offsets = {0, 1, 311, 623, 624, 1000};
  for (double p : {0.05, 0.1, 0.5, 0.9})
    for (int64_t n : sizes)
      for (int64_t offset : offsets) {
        SCOPED_TRACE("p " + std::to_string(p) + " n " + std::to_string(n) + " offset " + std::to_string(offset));
        expect_same(with_torch({n}, offset, p), with_ours({n}, offset, p));
      }
}

TEST(TrainDropout, KeepsTheShareOneMinusPScaledByItsInverse) {
  torch::manual_seed(5);
  const double p = 0.25;
  torch::Tensor noise = dropout_noise(torch::zeros({200000}), p);
  const float kept = 1.0f / float(1 - p);
  EXPECT_TRUE(torch::logical_or(noise.eq(0), noise.eq(kept)).all().item<bool>());
  EXPECT_NEAR(noise.ne(0).to(torch::kFloat64).mean().item<double>(), 1 - p, 0.005);
}

TEST(TrainDropout, EqualsTorchOnBatchesAndNonContiguousInputs) {
  expect_same(with_torch({8, 137, 128}, 17, 0.05), with_ours({8, 137, 128}, 17, 0.05));
  auto transposed = [](auto dropout) {
    return [dropout](const torch::Tensor& x, double p) { return dropout(x.transpose(0, 1), p); };
  };
  const auto a = run(transposed([](const torch::Tensor& x, double p) { return torch::dropout(x, p, true); }),
                     {64, 33}, 3, 0.3);
  const auto b = run(transposed([](const torch::Tensor& x, double p) { return train_dropout(x, p); }), {64, 33}, 3,
                     0.3);
  expect_same(a, b);
}

TEST(TrainDropout, FallsBackToTorchWhereItCannotDrawTheSameStream) {
  auto as_double = [](auto dropout) {
    return [dropout](const torch::Tensor& x, double p) { return dropout(x.to(torch::kFloat64), p); };
  };
  expect_same(run(as_double([](const torch::Tensor& x, double p) { return torch::dropout(x, p, true); }), {999}, 0, 0.1),
              run(as_double([](const torch::Tensor& x, double p) { return train_dropout(x, p); }), {999}, 0, 0.1));
  torch::Tensor x = torch::randn({10});
  EXPECT_TRUE(torch::equal(train_dropout(x, 0.0), x));
  EXPECT_TRUE(torch::equal(train_dropout(x, 1.0), torch::zeros({10})));
}

// Sampling distributions as the generator's sampler makes them: a softmax over a top-k
// (zeros elsewhere), a flat one, a one-hot one and one with tiny entries.
std::vector<torch::Tensor> distributions(int64_t vocab, int64_t seed) {
  torch::manual_seed(seed);
  torch::Tensor logits = torch::randn({vocab}) * 3;
  const auto kth = std::get<0>(torch::topk(logits, std::min<int64_t>(20, vocab))).min();
  torch::Tensor topk = torch::softmax(logits.masked_fill(logits < kth, -INFINITY), 0);
  torch::Tensor one_hot = torch::zeros({vocab});
  one_hot[vocab / 2] = 1;
  torch::Tensor tiny = torch::softmax(logits * 40, 0);
  return {topk, torch::softmax(logits, 0), torch::full({vocab}, 1.0f / float(vocab)), one_hot, tiny};
}

TEST(DrawCategorical, EqualsTorchMultinomialAndLeavesTheGeneratorAsItDoes) {
  for (int64_t vocab : {1, 7, 313, 1297})
    for (int64_t seed = 0; seed < 25; ++seed)
      for (const auto& probs : distributions(vocab, seed)) {
        at::Generator theirs = at::make_generator<at::CPUGeneratorImpl>(uint64_t(seed) + 11);
        at::Generator ours = at::make_generator<at::CPUGeneratorImpl>(uint64_t(seed) + 11);
        for (int draw = 0; draw < 4; ++draw)
          ASSERT_EQ(draw_categorical(probs, ours), torch::multinomial(probs, 1, false, theirs).item<int64_t>())
              << "vocab " << vocab << " seed " << seed << " draw " << draw;
        EXPECT_TRUE(torch::equal(torch::rand({50}, ours), torch::rand({50}, theirs)));
      }
}

TEST(DrawCategorical, FollowsTheDistribution) {
  at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(3);
  torch::Tensor probs = torch::tensor({0.5f, 0.0f, 0.3f, 0.2f});
  std::vector<double> freq(4, 0);
  const int draws = 20000;
  for (int i = 0; i < draws; ++i) freq[size_t(draw_categorical(probs, gen))] += 1.0 / draws;
  EXPECT_NEAR(freq[0], 0.5, 0.015);
  EXPECT_EQ(freq[1], 0.0);
  EXPECT_NEAR(freq[2], 0.3, 0.015);
  EXPECT_NEAR(freq[3], 0.2, 0.015);
}

TEST(DrawCategorical, InvalidProbabilitiesGetTorchsError) {
  at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(3);
  EXPECT_THROW(draw_categorical(torch::tensor({0.5f, NAN}), gen), c10::Error);
  EXPECT_THROW(draw_categorical(torch::tensor({0.5f, -0.1f}), gen), c10::Error);
  EXPECT_THROW(draw_categorical(torch::zeros({3}), gen), c10::Error);
}

}  // namespace
}  // namespace mg::test
