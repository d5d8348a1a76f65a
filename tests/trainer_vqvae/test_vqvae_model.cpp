// VQ-VAE model: shapes, nearest code, EMA update / dead-code reset by hand, reference
// names, the fixture clip through encode -> decode, and the python3-torch oracle.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "checkpoints/safetensors/safetensors.h"
#include "dataprep/motion/recovery.h"
#include "dataprep/npy/npy.h"
#include "tests/common/test_env.h"
#include "tests/trainer_vqvae/vqvae_test_util.h"
#include "dataprep/motion/normalization.h"
#include "trainer/vqvae/vqvae_model.h"
#include "trainer/vqvae/vqvae_weights.h"
#include "trainer/training/window_sampler.h"

namespace mg {
namespace {

TEST(VqvaeModel, ShapesForLengths4To200) {
  torch::manual_seed(1);
  Vqvae model(263, test::tiny_model());
  model->eval();
  for (int64_t t = 4; t <= 200; t += 4) {
    auto x = torch::randn({2, t, 263});
    auto codes = model->encode(x);
    ASSERT_EQ(codes.sizes(), (std::vector<int64_t>{2, t / 4})) << "T=" << t;
    EXPECT_GE(codes.min().item<int64_t>(), 0);
    EXPECT_LT(codes.max().item<int64_t>(), 16);
    auto y = model->decode(codes);
    ASSERT_EQ(y.sizes(), (std::vector<int64_t>{2, t, 263})) << "T=" << t;
    torch::NoGradGuard g;
    VqForward f = model->forward(x);
    ASSERT_EQ(f.recon.sizes(), x.sizes());
    EXPECT_TRUE(torch::equal(f.codes, codes));
  }
}

TEST(VqvaeModel, ReferenceNamesAndPaperParameterCount) {
  Vqvae model(263, VqvaeModelOptions{});
  auto named = vqvae_named_tensors(model);
  ASSERT_EQ(named.size(), 67u);  // docs/formats.md#vq-vae-weights
  int64_t params = 0;
  std::map<std::string, std::vector<int64_t>> shapes;
  for (const auto& [n, t] : named) {
    shapes[n] = t.sizes().vec();
    if (n != "vqvae.quantizer.codebook") params += t.numel();
  }
  EXPECT_EQ(params, 19436807);
  EXPECT_EQ(shapes["vqvae.encoder.model.0.weight"], (std::vector<int64_t>{512, 263, 3}));
  EXPECT_EQ(shapes["vqvae.encoder.model.2.0.weight"], (std::vector<int64_t>{512, 512, 4}));
  EXPECT_EQ(shapes["vqvae.encoder.model.3.1.model.2.conv2.weight"], (std::vector<int64_t>{512, 512, 1}));
  EXPECT_EQ(shapes["vqvae.decoder.model.2.2.weight"], (std::vector<int64_t>{512, 512, 3}));
  EXPECT_EQ(shapes["vqvae.decoder.model.6.weight"], (std::vector<int64_t>{263, 512, 3}));
  EXPECT_EQ(shapes["vqvae.decoder.model.6.bias"], (std::vector<int64_t>{263}));
  EXPECT_EQ(shapes["vqvae.quantizer.codebook"], (std::vector<int64_t>{512, 512}));
  // Reversed dilations: index 0 of every Resnet1D has dilation 9 (docs/method.md#architecture).
  auto* resnet = model->encoder->model->ptr(2)->as<ConvStackImpl>()->ptr(1)->as<Resnet1DImpl>();
  auto* block0 = resnet->model->ptr(0)->as<ResConv1DBlockImpl>();
  auto* block2 = resnet->model->ptr(2)->as<ResConv1DBlockImpl>();
  EXPECT_EQ((*block0->conv1->options.dilation())[0], 9);
  EXPECT_EQ((*block2->conv1->options.dilation())[0], 1);
}

TEST(VqvaeQuantizer, NearestMatchesBruteForceAndTiesTakeLowestIndex) {
  torch::manual_seed(3);
  Quantizer q(32, 6, 0.99);
  q->codebook.copy_(torch::randn({32, 6}));
  q->codebook[20].copy_(q->codebook[7]);  // a duplicated code: 7 must win over 20
  auto x = torch::randn({200, 6});
  x[5].copy_(q->codebook[7]);
  auto got = q->nearest(x);
  auto xa = x.accessor<float, 2>();
  auto ca = q->codebook.accessor<float, 2>();
  for (int i = 0; i < 200; ++i) {
    int best = 0;
    double best_d = INFINITY;
    for (int k = 0; k < 32; ++k) {
      double d = 0;
      for (int j = 0; j < 6; ++j) d += (double(xa[i][j]) - ca[k][j]) * (double(xa[i][j]) - ca[k][j]);
      if (d < best_d - 1e-9) { best_d = d; best = k; }
    }
    ASSERT_EQ(got[i].item<int64_t>(), best) << "row " << i;
  }
  EXPECT_EQ(got[5].item<int64_t>(), 7);
}

// K = 4, D = 2, M = 4 (no tiling, so no noise), mu = 0.5. By hand:
//   codes = [0, 0, 1, 1]; n = [2, 2, 0, 0]; s = [[1,1], [20,0], 0, 0]
//   count' = 0.5*[1, 1, 1.5, 1] + 0.5*n = [1.5, 1.5, 0.75, 0.5]
//   sum'   = 0.5*[[0,0],[10,0],[0,15],[100,100]] + 0.5*s = [[.5,.5],[15,0],[0,7.5],[50,50]]
//   codes 0, 1 alive -> sum'/count' = [1/3, 1/3], [10, 0]; 2, 3 dead -> x[2], x[3].
TEST(VqvaeQuantizer, EmaUpdateAndDeadCodeResetByHand) {
  Quantizer q(4, 2, 0.5);
  q->codebook.copy_(torch::tensor({0.f, 0.f, 10.f, 0.f, 0.f, 10.f, 100.f, 100.f}).view({4, 2}));
  q->code_sum.copy_(torch::tensor({0.f, 0.f, 10.f, 0.f, 0.f, 15.f, 100.f, 100.f}).view({4, 2}));
  q->code_count.copy_(torch::tensor({1.f, 1.f, 1.5f, 1.f}));
  q->initialized = true;
  auto x = torch::tensor({1.f, 0.f, 0.f, 1.f, 9.f, 1.f, 11.f, -1.f}).view({4, 2});
  auto codes = q->nearest(x);
  ASSERT_TRUE(torch::equal(codes, torch::tensor({0, 0, 1, 1}, torch::kInt64)));
  q->ema_update(x, codes, 99);
  EXPECT_TRUE(torch::allclose(q->code_count, torch::tensor({1.5f, 1.5f, 0.75f, 0.5f})));
  EXPECT_TRUE(torch::allclose(q->code_sum, torch::tensor({.5f, .5f, 15.f, 0.f, 0.f, 7.5f, 50.f, 50.f}).view({4, 2})));
  auto want = torch::tensor({1.f / 3, 1.f / 3, 10.f, 0.f, 9.f, 1.f, 11.f, -1.f}).view({4, 2});
  EXPECT_TRUE(torch::allclose(q->codebook, want)) << q->codebook;
  // Perplexity of codes [0,0,1,1]: two equally used codes -> 2.
  EXPECT_NEAR(q->perplexity(codes), 2.0, 1e-5);
}

TEST(VqvaeQuantizer, InitTilesSmallBatchWithSmallNoise) {
  Quantizer q(5, 4, 0.99);
  auto x = torch::arange(8, torch::kFloat32).view({2, 4});
  q->init_codebook(x, 11);
  EXPECT_TRUE(q->initialized);
  auto tiled = torch::cat({x, x, x}).slice(0, 0, 5);  // ceil(5/2) = 3 copies, first 5 rows
  auto diff = (q->codebook - tiled).abs();
  const double sigma = 0.01 / 2.0;
  EXPECT_LT(diff.max().item<double>(), 6 * sigma);
  EXPECT_GT(diff.max().item<double>(), 0.0);  // noise was added
  EXPECT_TRUE(torch::equal(q->code_sum, q->codebook));
  EXPECT_TRUE(torch::equal(q->code_count, torch::ones({5})));
  Quantizer again(5, 4, 0.99);
  again->init_codebook(x, 11);
  EXPECT_TRUE(torch::equal(again->codebook, q->codebook));  // seeded
}

TEST(VqvaeModel, DeterministicGivenSeed) {
  auto run = [](uint64_t noise) {
    torch::manual_seed(42);
    Vqvae m(263, test::tiny_model());
    m->train();
    auto x = torch::randn({3, 16, 263});
    VqForward f = m->forward(x, noise);
    return std::make_pair(f.codes, m->quantizer->codebook.clone());
  };
  auto a = run(5), b = run(5);
  EXPECT_TRUE(torch::equal(a.first, b.first));
  EXPECT_TRUE(torch::equal(a.second, b.second));
  WindowSampler s1({0, 1, 2}, {70, 16, 40}, 16, 4, 9), s2({0, 1, 2}, {70, 16, 40}, 16, 4, 9);
  auto late = s1.batch_at(7);
  s1.batch_at(1);
  for (int64_t step : {7, 1, 3}) {
    auto want = s2.batch_at(step);
    auto got = s1.batch_at(step);
    for (size_t i = 0; i < want.size(); ++i) {
      ASSERT_EQ(got[i].clip, want[i].clip);
      ASSERT_EQ(got[i].offset, want[i].offset);
    }
  }
  for (const auto& w : late) EXPECT_LE(w.offset + 16, std::vector<int64_t>({70, 16, 40})[w.clip]);
}

TEST(VqvaeModel, FixtureClipEncodeDecode) {
  MG_REQUIRE_FIXTURES();
  std::vector<int64_t> shape;
  auto clip = read_npy_f32(test::fixture("humanml3d/new_joint_vecs/012314.npy"), &shape);
  auto mean = read_npy_f32(test::fixture("t2m_evaluator_meta/t2m_mean.npy"));
  auto std = read_npy_f32(test::fixture("t2m_evaluator_meta/t2m_std.npy"));
  ASSERT_EQ(shape, (std::vector<int64_t>{170, 263}));
  const int64_t rows = 168;  // floor(170 / 4) * 4
  normalize_rows(clip.data(), rows, 263, mean, std);
  torch::manual_seed(7);
  Vqvae model(263, test::tiny_model());
  model->train();
  auto x = torch::from_blob(clip.data(), {1, rows, 263}).clone();
  model->forward(x, 1);  // initialise the codebook from this clip
  model->eval();
  auto codes = model->encode(x);
  ASSERT_EQ(codes.sizes(), (std::vector<int64_t>{1, 42}));
  auto y = model->decode(codes);
  ASSERT_EQ(y.sizes(), (std::vector<int64_t>{1, rows, 263}));
  ASSERT_TRUE(torch::isfinite(y).all().item<bool>());
  std::vector<float> feats(y.data_ptr<float>(), y.data_ptr<float>() + y.numel());
  denormalize_rows(feats.data(), rows, 263, mean, std);
  auto joints = recover_from_ric(feats.data(), rows, 263);
  EXPECT_EQ(joints.size(), size_t(rows * 22 * 3));
}

}  // namespace
}  // namespace mg
