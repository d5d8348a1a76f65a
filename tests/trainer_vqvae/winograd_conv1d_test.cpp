// winograd_conv1d against torch::conv1d: forward and every gradient over shapes that
// exercise partial tiles, T shorter than a tile, dilation longer than T, the fused
// upsample and both tile sizes; an element-wise finite-difference gradcheck in float64;
// needs_input_grad; determinism; the VQ-VAE's training step with and without it.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <cstdio>

#include "tests/trainer_vqvae/vqvae_test_util.h"
#include "trainer/vqvae/vqvae_model.h"
#include "trainer/vqvae/winograd_conv1d.h"

namespace mg {
namespace {

struct Case {
  int64_t n, cin, cout, t, d;
  bool up;
  int tile;  // 0 = picked
};

struct Result {
  torch::Tensor y, dx, dw, db;
};

// Forward and the gradients of sum(y * g).
Result run(bool wino, const torch::Tensor& x0, const torch::Tensor& w0, const torch::Tensor& b0,
           const torch::Tensor& g, const Case& c) {
  auto x = x0.clone().requires_grad_(true), w = w0.clone().requires_grad_(true),
       b = b0.clone().requires_grad_(true);
  torch::Tensor y = wino ? winograd_conv1d(x, w, b, c.d, c.up, c.tile)
                         : torch::conv1d(c.up ? x.repeat_interleave(2, -1) : x, w, b, 1, c.d, c.d);
  (y * g).sum().backward();
  return {y.detach(), x.grad(), w.grad(), b.grad()};
}

double max_abs(const torch::Tensor& t) { return t.abs().max().item<double>(); }

// Error of a float32 result against the float64 reference, relative to the reference's
// largest magnitude.
double rel_err(const torch::Tensor& got, const torch::Tensor& ref64) {
  return max_abs(got.to(torch::kFloat64) - ref64) / std::max(max_abs(ref64), 1e-30);
}

const Case kCases[] = {
    {2, 5, 7, 13, 1, false, 4},    // T not a multiple of the tile
    {2, 5, 7, 13, 1, false, 2},
    {3, 8, 6, 16, 9, false, 0},    // dilation 9 at T=16 (phases of 1-2 outputs; picks m=2)
    {3, 8, 6, 16, 9, false, 4},
    {2, 6, 5, 32, 9, false, 0},
    {2, 6, 5, 16, 3, false, 4},
    {2, 4, 3, 4, 1, false, 4},     // exactly one tile
    {2, 4, 3, 4, 3, false, 4},
    {1, 3, 2, 1, 1, false, 4},     // T = 1
    {1, 3, 2, 1, 9, false, 2},
    {2, 3, 4, 2, 1, false, 0},
    {4, 32, 24, 64, 1, false, 4},  // the paper model's layer shapes, smaller channels
    {2, 37, 16, 64, 1, false, 4},  // the input layer's odd channel count
    {2, 6, 5, 8, 1, true, 4},      // fused upsample
    {2, 6, 5, 7, 1, true, 4},
    {2, 6, 5, 7, 1, true, 2},
    {1, 4, 3, 1, 1, true, 4},
};

// Float32: errors against a float64 torch::conv1d of the same inputs, next to the error
// of float32 torch::conv1d itself. The bound is 2e-6 of the largest reference value:
// fp32 epsilon is 6e-8, a dot product of ~3*C_in terms carries ~sqrt(3*C_in) ulps, and
// F(4,3)'s transform constants (up to 8 and 1/24) amplify rounding several times over
// direct. Measured: Winograd ~1e-6 worst case, torch::conv1d ~2e-7 (both printed).
TEST(VqvaeWinograd, MatchesTorchConv1dFloat32) {
  double worst = 0, worst_direct = 0;
  for (const Case& c : kCases) {
    torch::manual_seed(uint64_t(c.t * 131 + c.d * 7 + c.cin));
    const int64_t tout = c.up ? 2 * c.t : c.t;
    auto x = torch::randn({c.n, c.cin, c.t}), w = torch::randn({c.cout, c.cin, 3}) * 0.3,
         b = torch::randn({c.cout}), g = torch::randn({c.n, c.cout, tout});
    Result ours = run(true, x, w, b, g, c);
    Result direct = run(false, x, w, b, g, c);
    Result ref = run(false, x.to(torch::kFloat64), w.to(torch::kFloat64), b.to(torch::kFloat64),
                     g.to(torch::kFloat64), c);
    SCOPED_TRACE("n=" + std::to_string(c.n) + " cin=" + std::to_string(c.cin) + " cout=" +
                 std::to_string(c.cout) + " t=" + std::to_string(c.t) + " d=" + std::to_string(c.d) +
                 " up=" + std::to_string(c.up) + " tile=" + std::to_string(c.tile));
    ASSERT_EQ(ours.y.sizes(), direct.y.sizes());
    ASSERT_EQ(ours.dx.sizes(), x.sizes());
    ASSERT_EQ(ours.dw.sizes(), w.sizes());
    ASSERT_EQ(ours.db.sizes(), b.sizes());
    const double e[4] = {rel_err(ours.y, ref.y), rel_err(ours.dx, ref.dx), rel_err(ours.dw, ref.dw),
                         rel_err(ours.db, ref.db)};
    const double ed[4] = {rel_err(direct.y, ref.y), rel_err(direct.dx, ref.dx),
                          rel_err(direct.dw, ref.dw), rel_err(direct.db, ref.db)};
    const char* names[4] = {"y", "dx", "dw", "db"};
    for (int i = 0; i < 4; ++i) {
      EXPECT_LT(e[i], 2e-6) << names[i] << " (torch::conv1d float32: " << ed[i] << ")";
      worst = std::max(worst, e[i]);
      worst_direct = std::max(worst_direct, ed[i]);
    }
  }
  std::printf("worst float32 relative error vs float64 conv1d: Winograd %.3g, torch::conv1d %.3g\n",
              worst, worst_direct);
}

// Float64: agrees with torch::conv1d to rounding.
TEST(VqvaeWinograd, MatchesTorchConv1dFloat64) {
  for (const Case& c : kCases) {
    torch::manual_seed(uint64_t(c.t + c.d + 5));
    const int64_t tout = c.up ? 2 * c.t : c.t;
    auto o = torch::TensorOptions().dtype(torch::kFloat64);
    auto x = torch::randn({c.n, c.cin, c.t}, o), w = torch::randn({c.cout, c.cin, 3}, o),
         b = torch::randn({c.cout}, o), g = torch::randn({c.n, c.cout, tout}, o);
    Result ours = run(true, x, w, b, g, c), ref = run(false, x, w, b, g, c);
    EXPECT_LT(max_abs(ours.y - ref.y), 1e-12 * std::max(1.0, max_abs(ref.y)));
    EXPECT_LT(max_abs(ours.dx - ref.dx), 1e-12 * std::max(1.0, max_abs(ref.dx)));
    EXPECT_LT(max_abs(ours.dw - ref.dw), 1e-12 * std::max(1.0, max_abs(ref.dw)));
    EXPECT_LT(max_abs(ours.db - ref.db), 1e-12 * std::max(1.0, max_abs(ref.db)));
  }
}

// Element-wise central differences of L = sum(y * g) for every input, weight and bias
// element (gradcheck in float64; L is bilinear, so the difference quotient is exact up to
// rounding and 1e-7 is a tight bound).
TEST(VqvaeWinograd, FiniteDifferenceGradcheckFloat64) {
  const Case cases[] = {{2, 3, 2, 7, 2, false, 4}, {2, 3, 2, 5, 1, true, 4}, {1, 2, 3, 6, 3, false, 2}};
  for (const Case& c : cases) {
    torch::manual_seed(3);
    auto o = torch::TensorOptions().dtype(torch::kFloat64);
    const int64_t tout = c.up ? 2 * c.t : c.t;
    auto x = torch::randn({c.n, c.cin, c.t}, o), w = torch::randn({c.cout, c.cin, 3}, o),
         b = torch::randn({c.cout}, o), g = torch::randn({c.n, c.cout, tout}, o);
    Result an = run(true, x, w, b, g, c);
    auto loss = [&](const torch::Tensor& xx, const torch::Tensor& ww, const torch::Tensor& bb) {
      torch::NoGradGuard ng;
      return (winograd_conv1d(xx, ww, bb, c.d, c.up, c.tile) * g).sum().item<double>();
    };
    const double h = 1e-4;
    auto check = [&](torch::Tensor param, const torch::Tensor& grad, int which) {
      auto flat = param.view(-1);
      for (int64_t i = 0; i < flat.numel(); ++i) {
        const double v = flat[i].item<double>();
        flat[i] = v + h;
        const double lp = loss(x, w, b);
        flat[i] = v - h;
        const double lm = loss(x, w, b);
        flat[i] = v;
        EXPECT_NEAR((lp - lm) / (2 * h), grad.view(-1)[i].item<double>(), 1e-7)
            << "input " << which << " element " << i;
      }
    };
    check(x, an.dx, 0);
    check(w, an.dw, 1);
    check(b, an.db, 2);
  }
}

TEST(VqvaeWinograd, OnlyRequestedGradientsAndNoBias) {
  torch::manual_seed(4);
  auto x = torch::randn({2, 4, 12}), w = torch::randn({3, 4, 3}).requires_grad_(true);
  auto y = winograd_conv1d(x, w, torch::Tensor(), 3);  // x without grad, no bias
  auto ref = torch::conv1d(x, w.detach(), {}, 1, 3, 3);
  EXPECT_LT(max_abs(y.detach() - ref), 1e-5);
  y.sum().backward();
  EXPECT_FALSE(x.grad().defined());
  ASSERT_TRUE(w.grad().defined());
  auto w2 = w.detach().clone().requires_grad_(true);
  torch::conv1d(x, w2, {}, 1, 3, 3).sum().backward();
  EXPECT_LT(max_abs(w.grad() - w2.grad()), 1e-4);
}

TEST(VqvaeWinograd, Deterministic) {
  torch::manual_seed(5);
  Case c{4, 24, 20, 64, 3, false, 4};
  auto x = torch::randn({4, 24, 64}), w = torch::randn({20, 24, 3}), b = torch::randn({20}),
       g = torch::randn({4, 20, 64});
  Result r1 = run(true, x, w, b, g, c), r2 = run(true, x, w, b, g, c);
  EXPECT_TRUE(torch::equal(r1.y, r2.y));
  EXPECT_TRUE(torch::equal(r1.dx, r2.dx));
  EXPECT_TRUE(torch::equal(r1.dw, r2.dw));
  EXPECT_TRUE(torch::equal(r1.db, r2.db));
}

TEST(VqvaeWinograd, CostModel) {
  EXPECT_EQ(winograd_tiles(64, 1, 4), 16);
  EXPECT_EQ(winograd_tiles(13, 1, 4), 4);
  EXPECT_EQ(winograd_tiles(16, 9, 4), 9);   // 7 phases of 2 outputs, 2 of 1
  EXPECT_EQ(winograd_tiles(16, 9, 2), 9);
  EXPECT_EQ(winograd_tiles(1, 9, 4), 1);
  EXPECT_EQ(conv1d_k3_direct_macs(64), 192);
  EXPECT_EQ(conv1d_k3_winograd_macs(64, 1, 4), 96);   // 2x fewer
  EXPECT_EQ(conv1d_k3_winograd_macs(16, 9, 2), 36);   // vs 54 for m=4, 48 direct
  EXPECT_EQ(winograd_pick_tile(64, 1), 4);
  EXPECT_EQ(winograd_pick_tile(16, 9), 2);
  EXPECT_EQ(winograd_pick_tile(32, 9), 4);
}

// The tiny VQ-VAE: a training forward + backward with Winograd matches the torch::conv1d
// path (same loss and gradients to float32 rounding), and eval / no-grad forwards do not
// use it (bit-identical either way).
TEST(VqvaeWinograd, VqvaeTrainingStepMatchesDirect) {
  torch::manual_seed(6);
  auto x = torch::randn({3, 32, 263});
  auto grads = [&](bool on) {
    torch::manual_seed(7);
    Vqvae model(263, test::tiny_model());
    set_winograd(model, on);
    model->train();
    VqForward f = model->forward(x, 11);
    auto loss = torch::nn::functional::smooth_l1_loss(f.recon, x) + 0.02 * f.commit;
    loss.backward();
    std::vector<torch::Tensor> g{loss.detach()};
    for (const auto& p : model->named_parameters()) g.push_back(p.value().grad().clone());
    return std::make_pair(g, f.codes);
  };
  auto [on, codes_on] = grads(true);
  auto [off, codes_off] = grads(false);
  ASSERT_EQ(on.size(), off.size());
  EXPECT_TRUE(torch::equal(codes_on, codes_off));
  for (size_t i = 0; i < on.size(); ++i)
    EXPECT_LT(max_abs(on[i] - off[i]), 1e-4 * std::max(1.0, max_abs(off[i]))) << "tensor " << i;

  torch::manual_seed(7);
  Vqvae model(263, test::tiny_model());
  model->eval();
  auto codes = model->encode(x);
  auto y1 = model->decode(codes);
  set_winograd(model, false);
  EXPECT_TRUE(torch::equal(model->encode(x), codes));
  EXPECT_TRUE(torch::equal(model->decode(codes), y1));
}

}  // namespace
}  // namespace mg
