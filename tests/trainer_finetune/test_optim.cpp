// AdamW over flat buffers against libtorch's own torch::optim::AdamW (an independent
// implementation of the same update), and the schedules against values worked by hand.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "trainer/finetune/adamw.h"
#include "trainer/finetune/schedule.h"

namespace mg {
namespace {

TEST(LrSchedule, WarmupThenConstant) {
  LrSchedule s{3e-3, 0.0, 100, 585, false};
  EXPECT_DOUBLE_EQ(s.at(0), 3e-5);    // 3e-3 * 1 / 100: the first step already moves
  EXPECT_DOUBLE_EQ(s.at(49), 1.5e-3);
  EXPECT_DOUBLE_EQ(s.at(99), 3e-3);
  EXPECT_DOUBLE_EQ(s.at(100), 3e-3);
  EXPECT_DOUBLE_EQ(s.at(584), 3e-3);
}

TEST(LrSchedule, WarmupThenCosine) {
  LrSchedule s{1e-3, 1e-4, 10, 110, true};
  EXPECT_DOUBLE_EQ(s.at(9), 1e-3);
  EXPECT_DOUBLE_EQ(s.at(10), 1e-3);                       // p = 0
  EXPECT_NEAR(s.at(60), 1e-4 + 0.9e-3 * 0.5, 1e-15);      // p = 1/2: halfway
  EXPECT_NEAR(s.at(110), 1e-4, 1e-15);                    // p = 1: the floor
  EXPECT_NEAR(s.at(500), 1e-4, 1e-15);                    // clamped past the end
  LrSchedule none{2e-3, 0.0, 0, 10, false};
  EXPECT_DOUBLE_EQ(none.at(0), 2e-3);
}

TEST(FlatBuffers, NormAndScale) {
  float a[2] = {3.0f, 4.0f};
  EXPECT_DOUBLE_EQ(l2_norm(a, 2), 5.0);
  scale(a, 2, 0.5f);
  EXPECT_EQ(a[0], 1.5f);
  EXPECT_EQ(a[1], 2.0f);
}

TEST(AdamW, MatchesTorchOptimAdamW) {
  torch::manual_seed(3);
  const int64_t n = 257;
  torch::Tensor p = torch::randn({n});
  torch::Tensor ref = p.clone().requires_grad_(true);
  std::vector<float> mine(p.data_ptr<float>(), p.data_ptr<float>() + n);
  AdamWOptions o{0.9, 0.999, 1e-8, 0.01};
  torch::optim::AdamW torch_opt({ref}, torch::optim::AdamWOptions(1e-3).betas({0.9, 0.999}).eps(1e-8).weight_decay(0.01));
  const double lrs[] = {1e-3, 5e-3, 2e-2, 2e-2, 1e-2, 3e-3};
  AdamW adam(size_t(n), o);
  for (double lr : lrs) {
    torch::Tensor g = torch::randn({n}) * 0.1;
    ref.mutable_grad() = g.clone();
    static_cast<torch::optim::AdamWOptions&>(torch_opt.param_groups()[0].options()).lr(lr);
    torch_opt.step();
    adam.step(mine.data(), g.data_ptr<float>(), lr);
  }
  EXPECT_EQ(adam.steps_taken(), 6);
  const float* want = ref.data_ptr<float>();
  for (int64_t i = 0; i < n; ++i) ASSERT_NEAR(mine[size_t(i)], want[i], 1e-6 * (1 + std::fabs(want[i]))) << i;
}

TEST(AdamW, RestoreContinuesIdentically) {
  const size_t n = 16;
  std::vector<float> p1(n, 0.5f), p2, g(n);
  for (size_t i = 0; i < n; ++i) g[i] = float(i) * 0.01f - 0.07f;
  AdamW a(n, {}), b(n, {});
  a.step(p1.data(), g.data(), 1e-2);
  p2 = p1;
  b.restore(a.steps_taken(), a.exp_avg().data(), a.exp_avg_sq().data(), n);
  a.step(p1.data(), g.data(), 1e-2);
  b.step(p2.data(), g.data(), 1e-2);
  EXPECT_EQ(p1, p2);  // bit-identical
  EXPECT_THROW(b.restore(1, a.exp_avg().data(), a.exp_avg_sq().data(), n - 1), std::exception);
}

}  // namespace
}  // namespace mg
