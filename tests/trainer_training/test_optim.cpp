// AdamW against libtorch's own torch::optim::AdamW (an independent implementation of the
// same update), its checkpoint round trip, the flat gradient layout, and the schedules
// against values worked by hand.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "core/error.h"
#include "tests/common/test_env.h"
#include "trainer/training/adamw.h"
#include "trainer/training/flat_gradients.h"
#include "trainer/training/lr_schedule.h"

namespace mg {
namespace {

TEST(LrSchedule, WarmupThenConstant) {
  LrSchedule s;
  s.lr = 3e-3;
  s.warmup_steps = 100;
  EXPECT_DOUBLE_EQ(s.at(0), 3e-5);  // 3e-3 * 1 / 100: the first update already moves
  EXPECT_DOUBLE_EQ(s.at(49), 1.5e-3);
  EXPECT_DOUBLE_EQ(s.at(99), 3e-3);
  EXPECT_DOUBLE_EQ(s.at(100), 3e-3);
  EXPECT_DOUBLE_EQ(s.at(584), 3e-3);
}

TEST(LrSchedule, WarmupThenCosine) {
  LrSchedule s;
  s.lr = 1e-3;
  s.min_lr = 1e-4;
  s.warmup_steps = 10;
  s.total_steps = 110;
  s.decay = LrSchedule::Decay::Cosine;
  EXPECT_DOUBLE_EQ(s.at(9), 1e-3);
  EXPECT_DOUBLE_EQ(s.at(10), 1e-3);                   // p = 0
  EXPECT_NEAR(s.at(60), 1e-4 + 0.9e-3 * 0.5, 1e-15);  // p = 1/2: halfway
  EXPECT_NEAR(s.at(110), 1e-4, 1e-15);                // p = 1: the floor
  EXPECT_NEAR(s.at(500), 1e-4, 1e-15);                // clamped past the end
  EXPECT_TRUE(s.depends_on_total_steps());
}

TEST(LrSchedule, WarmupThenMultiStep) {
  LrSchedule s;
  s.lr = 2e-4;
  s.warmup_steps = 1000;
  s.decay = LrSchedule::Decay::MultiStep;
  s.milestones = {201000, 250000};
  s.gamma = 0.05;
  EXPECT_DOUBLE_EQ(s.at(0), 2e-4 / 1000);
  EXPECT_DOUBLE_EQ(s.at(999), 2e-4);
  EXPECT_DOUBLE_EQ(s.at(200999), 2e-4);
  EXPECT_DOUBLE_EQ(s.at(201000), 2e-4 * 0.05);
  EXPECT_DOUBLE_EQ(s.at(250000), 2e-4 * 0.05 * 0.05);
  EXPECT_FALSE(s.depends_on_total_steps());
  EXPECT_THROW(parse_decay("linear", "x.schedule"), Error);
  EXPECT_EQ(parse_decay("multistep", "x"), LrSchedule::Decay::MultiStep);
}

TEST(FlatGradients, GatherScatterAndNorm) {
  auto a = torch::zeros({2, 3}).requires_grad_(), b = torch::zeros({4}).requires_grad_();
  FlatGradients flat({{"a", a}, {"b", b}});
  ASSERT_EQ(flat.size(), 10u);
  std::vector<float> buf(10, 7.0f);
  flat.gather(buf.data());  // no gradients yet: zeros
  for (float v : buf) EXPECT_EQ(v, 0.0f);
  (a.sum() * 2 + (b * b).sum()).backward();
  flat.gather(buf.data());
  for (int i = 0; i < 6; ++i) EXPECT_EQ(buf[size_t(i)], 2.0f);
  for (int i = 6; i < 10; ++i) EXPECT_EQ(buf[size_t(i)], 0.0f);
  for (size_t i = 0; i < 10; ++i) buf[i] = float(i);
  flat.scatter(buf.data());
  EXPECT_EQ(a.grad()[1][2].item<float>(), 5.0f);
  EXPECT_EQ(b.grad()[3].item<float>(), 9.0f);
  flat.zero();
  EXPECT_EQ(a.grad().abs().sum().item<float>(), 0.0f);
  float v[2] = {3.0f, 4.0f};
  EXPECT_DOUBLE_EQ(l2_norm(v, 2), 5.0);
  scale(v, 2, 0.5f);
  EXPECT_EQ(v[0], 1.5f);
  EXPECT_EQ(v[1], 2.0f);
}

TEST(AdamW, MatchesTorchOptimAdamW) {
  torch::manual_seed(3);
  torch::Tensor mine = torch::randn({257}).requires_grad_(), w = torch::randn({3, 5}).requires_grad_();
  torch::Tensor ref = mine.detach().clone().requires_grad_(), ref_w = w.detach().clone().requires_grad_();
  torch::optim::AdamW torch_opt({ref, ref_w},
                                torch::optim::AdamWOptions(1e-3).betas({0.9, 0.999}).eps(1e-8).weight_decay(0.01));
  AdamW adam({{"p", mine}, {"w", w}}, {0.9, 0.999, 1e-8, 0.01});
  for (double lr : {1e-3, 5e-3, 2e-2, 2e-2, 1e-2, 3e-3}) {
    torch::Tensor g = torch::randn({257}) * 0.1, gw = torch::randn({3, 5});
    mine.mutable_grad() = g.clone();
    w.mutable_grad() = gw.clone();
    ref.mutable_grad() = g.clone();
    ref_w.mutable_grad() = gw.clone();
    static_cast<torch::optim::AdamWOptions&>(torch_opt.param_groups()[0].options()).lr(lr);
    torch_opt.step();
    adam.step(lr);
  }
  EXPECT_EQ(adam.steps_taken(), 6);
  EXPECT_TRUE(torch::allclose(mine, ref, 1e-6, 1e-7));
  EXPECT_TRUE(torch::allclose(w, ref_w, 1e-6, 1e-7));
}

// The one-pass update against torch.optim.AdamW's five ops written out here, bit for bit:
// vector bodies and scalar tails of every width, several parallel chunks, with and without
// weight decay, over several steps (so the moments must be equal too).
TEST(AdamW, TheFusedUpdateGivesTheTorchOpsBits) {
#if defined(__x86_64__)
  // torch's CPU kernels on every x86 level with FMA fuse add_'s and addcmul_'s products.
  if (__builtin_cpu_supports("fma")) {
    EXPECT_TRUE(AdamW::fused_on_this_cpu());
  }
#endif
  const AdamWOptions o{0.9, 0.95, 1e-8, 0.0};
  for (double wd : {0.0, 0.01}) {
    for (int64_t n : {1, 7, 15, 16, 17, 33, 100, 4097, 70000, 100003}) {
      torch::manual_seed(uint64_t(n));
      torch::Tensor p = torch::randn({n}).requires_grad_();
      torch::Tensor ref = p.detach().clone(), m = torch::zeros({n}), v = torch::zeros({n});
      AdamW adam({{"p", p}}, {o.beta1, o.beta2, o.eps, wd});
      int t = 0;
      for (double lr : {1e-3, 4e-3, 2e-3}) {
        const torch::Tensor g = torch::randn({n}) * 0.05;
        p.mutable_grad() = g.clone();
        adam.step(lr);
        ++t;
        const double bc1 = 1 - std::pow(o.beta1, t), bc2 = 1 - std::pow(o.beta2, t);
        ref.mul_(1 - lr * wd);
        m.mul_(o.beta1).add_(g, 1 - o.beta1);
        v.mul_(o.beta2).addcmul_(g, g, 1 - o.beta2);
        ref.addcdiv_(m, (v.sqrt() / std::sqrt(bc2)).add_(o.eps), -lr / bc1);
        ASSERT_TRUE(torch::equal(p.detach(), ref)) << "n " << n << " wd " << wd << " step " << t;
      }
    }
  }
  // A parameter the loop cannot take (not contiguous) goes through the torch ops.
  torch::Tensor base = torch::randn({6, 5});
  torch::Tensor q = base.t().requires_grad_(), ref = base.t().clone();
  AdamW adam({{"q", q}}, o);
  const torch::Tensor g = torch::randn({5, 6});
  q.mutable_grad() = g.clone();
  adam.step(1e-2);
  torch::Tensor m = g * (1 - o.beta1), v = g * g * (1 - o.beta2);
  ref.addcdiv_(m, (v.sqrt() / std::sqrt(1 - o.beta2)).add_(o.eps), -1e-2 / (1 - o.beta1));
  EXPECT_TRUE(torch::allclose(q.detach(), ref, 1e-6, 1e-7));
}

TEST(AdamW, OneStepByHand) {
  // g = 0.5, lr 0.1, betas (0.9, 0.99): m_hat / (sqrt(v_hat) + eps) = 1, so
  // p = p * (1 - lr * wd) - lr.
  auto p = torch::ones({1}).requires_grad_();
  AdamW opt({{"p", p}}, {0.9, 0.99, 1e-8, 0.1});
  (p * 0.5).sum().backward();
  opt.step(0.1);
  EXPECT_NEAR(p.item<double>(), 1.0 * (1 - 0.01) - 0.1, 1e-6);
}

TEST(AdamW, SavedStateContinuesBitIdentically) {
  test::TempDir tmp;
  auto grad_of = [](int64_t n) { return torch::arange(n, torch::kFloat32) * 0.01 - 0.07; };
  auto p1 = torch::full({16}, 0.5).requires_grad_();
  AdamW a({{"p", p1}}, {});
  p1.mutable_grad() = grad_of(16);
  a.step(1e-2);
  a.save(tmp / "optimizer.safetensors");
  auto p2 = p1.detach().clone().requires_grad_();
  AdamW b({{"p", p2}}, {});
  b.load(tmp / "optimizer.safetensors");
  EXPECT_EQ(b.steps_taken(), 1);
  p1.mutable_grad() = grad_of(16);
  p2.mutable_grad() = grad_of(16);
  a.step(1e-2);
  b.step(1e-2);
  EXPECT_TRUE(torch::equal(p1, p2));  // bit-identical
  // Moments of another shape (another LoRA rank, another model size) are refused, naming the tensor.
  auto p3 = torch::zeros({8}).requires_grad_();
  AdamW c({{"p", p3}}, {});
  try {
    c.load(tmp / "optimizer.safetensors");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.field_name(), "exp_avg.p");
    EXPECT_EQ(e.exit_code(), kExitBadInput);
  }
}

TEST(AdamW, ParametersWithoutGradientsAreLeftAlone) {
  auto p = torch::ones({2}).requires_grad_(), q = torch::ones({2}).requires_grad_();
  AdamW opt({{"p", p}, {"q", q}}, {0.9, 0.999, 1e-8, 0.5});
  (p * 3).sum().backward();
  opt.step(0.1);
  EXPECT_LT(p[0].item<float>(), 1.0f);
  EXPECT_EQ(q[0].item<float>(), 1.0f);  // no decay without a gradient
}

}  // namespace
}  // namespace mg
