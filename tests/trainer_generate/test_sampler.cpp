// Sampler: the filtered distribution against a torch oracle written the way Hugging
// Face's TopK/TopP warpers are (a different formulation: top-p drops the lowest tokens
// whose ascending cumulative mass is <= 1 - p), hand-computed top-k ties and nucleus
// masses, greedy at temperature 0, masks, and per-row generators.
#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <sstream>

#include "core/error.h"
#include "tests/common/test_env.h"
#include "trainer/generate/sampler.h"

namespace mg {
namespace {

std::vector<at::Generator> generators(const std::vector<uint64_t>& seeds) {
  std::vector<at::Generator> g;
  for (uint64_t s : seeds) g.push_back(at::make_generator<at::CPUGeneratorImpl>(s));
  return g;
}

std::vector<double> to_vec(const torch::Tensor& t) {
  auto c = t.to(torch::kFloat64).contiguous();
  return std::vector<double>(c.data_ptr<double>(), c.data_ptr<double>() + c.numel());
}

TEST(Sampler, TopKKeepsTiesAtTheKthValue) {
  auto logits = torch::tensor({5.f, 3.f, 3.f, 3.f, 1.f, 0.f});
  auto p = to_vec(filtered_probabilities(logits, {1.0, 2, 1.0}));
  const double z = std::exp(5.0) + 3 * std::exp(3.0);  // the three 3s tie with the 2nd largest
  const double expect[] = {std::exp(5.0) / z, std::exp(3.0) / z, std::exp(3.0) / z, std::exp(3.0) / z, 0, 0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(p[size_t(i)], expect[i], 1e-6) << i;
  // k >= V and k = 0 are "off".
  auto all = to_vec(filtered_probabilities(logits, {1.0, 0, 1.0}));
  auto big = to_vec(filtered_probabilities(logits, {1.0, 50, 1.0}));
  for (int i = 0; i < 6; ++i) {
    EXPECT_GT(all[size_t(i)], 0);
    EXPECT_NEAR(all[size_t(i)], big[size_t(i)], 1e-7);
  }
}

TEST(Sampler, TopPKeepsTheSmallestSetReachingTheMass) {
  // Probabilities 0.5, 0.25, 0.15, 0.1 (logits are their logs, scrambled order).
  auto logits = torch::tensor({std::log(0.15f), std::log(0.5f), std::log(0.1f), std::log(0.25f)});
  auto p = to_vec(filtered_probabilities(logits, {1.0, 0, 0.7}));   // 0.5 + 0.25 reach 0.7
  EXPECT_NEAR(p[1], 2.0 / 3.0, 1e-6);
  EXPECT_NEAR(p[3], 1.0 / 3.0, 1e-6);
  EXPECT_EQ(p[0], 0);
  EXPECT_EQ(p[2], 0);
  p = to_vec(filtered_probabilities(logits, {1.0, 0, 0.8}));        // needs the 0.15 too
  EXPECT_NEAR(p[1], 0.5 / 0.9, 1e-6);
  EXPECT_NEAR(p[3], 0.25 / 0.9, 1e-6);
  EXPECT_NEAR(p[0], 0.15 / 0.9, 1e-6);
  EXPECT_EQ(p[2], 0);
  p = to_vec(filtered_probabilities(logits, {1.0, 0, 0.3}));        // the top token alone
  EXPECT_NEAR(p[1], 1.0, 1e-7);
}

TEST(Sampler, FilteredProbabilitiesMatchTorchOracle) {
  MG_REQUIRE_PYTHON("torch");
  torch::manual_seed(5);
  auto logits = torch::randn({40}) * 2.5;
  std::ostringstream vals;
  vals.precision(9);
  for (double v : to_vec(logits)) vals << v << ",";
  const SamplingOptions cases[] = {{0.8, 200, 1.0}, {0.8, 7, 1.0}, {1.3, 0, 0.9}, {0.7, 12, 0.6}, {1.0, 40, 0.95}};
  std::ostringstream script;
  script << "import torch\n"
         << "x = torch.tensor([" << vals.str() << "], dtype=torch.float32)\n"
         << "def filt(t, k, p):\n"
         << "    s = x / t\n"
         << "    if 0 < k < s.numel():\n"
         << "        s = s.masked_fill(s < torch.topk(s, k)[0][-1], float('-inf'))\n"
         << "    if p < 1:\n"
         << "        sl, si = torch.sort(s, descending=False)\n"
         << "        cum = sl.softmax(-1).cumsum(-1)\n"
         << "        rm = cum <= (1 - p)\n"
         << "        rm[-1] = False\n"
         << "        s = s.masked_fill(rm.scatter(0, si, rm), float('-inf'))\n"
         << "    return s.softmax(-1)\n";
  for (const auto& c : cases)
    script << "print(' '.join('%.9g' % v for v in filt(" << c.temperature << ", " << c.top_k << ", " << c.top_p
           << ").tolist()))\n";
  test::CommandResult r = test::run_python(script.str());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::istringstream lines(r.output);
  for (const auto& c : cases) {
    std::string line;
    ASSERT_TRUE(std::getline(lines, line)) << r.output;
    std::istringstream nums(line);
    auto ours = to_vec(filtered_probabilities(logits, c));
    int kept = 0;
    for (size_t i = 0; i < ours.size(); ++i) {
      double want = 0;
      ASSERT_TRUE(nums >> want);
      EXPECT_NEAR(ours[i], want, 2e-6) << "t " << c.temperature << " k " << c.top_k << " p " << c.top_p << " i " << i;
      kept += ours[i] > 0;
    }
    if (c.top_k == 7) {
      EXPECT_EQ(kept, 7);
    }
  }
}

TEST(Sampler, TemperatureZeroIsGreedyWithinTheMask) {
  auto logits = torch::tensor({{0.1f, 4.0f, 2.0f, -1.0f}, {3.0f, 1.0f, 2.5f, 0.0f}});
  auto gens = generators({1, 2});
  SamplingOptions greedy{0.0, 200, 1.0};
  auto out = sample_next(logits, {}, greedy, gens);
  EXPECT_EQ(out[0].item<int64_t>(), 1);
  EXPECT_EQ(out[1].item<int64_t>(), 0);
  auto mask = torch::tensor({{true, false, true, true}, {false, true, true, true}});
  out = sample_next(logits, mask, greedy, gens);
  EXPECT_EQ(out[0].item<int64_t>(), 2);
  EXPECT_EQ(out[1].item<int64_t>(), 2);
}

// Per-row temperatures (captions greedy beside sampled code answers): a row at 0 is its
// argmax whatever its generator, a row at 1 draws from its own generator as alone.
TEST(Sampler, PerRowTemperatures) {
  auto logits = torch::tensor({{0.1f, 4.0f, 3.9f, -1.0f}, {0.0f, 0.1f, 0.0f, 0.1f}});
  SamplingOptions opt{1.0, 0, 1.0};
  std::set<int64_t> first, second;
  for (uint64_t seed = 0; seed < 40; ++seed) {
    auto gens = generators({seed, seed + 100});
    auto out = sample_next(logits, {}, opt, gens, {0.0, 1.0});
    first.insert(out[0].item<int64_t>());
    second.insert(out[1].item<int64_t>());
    auto alone = generators({seed + 100});
    EXPECT_EQ(out[1].item<int64_t>(), sample_next(logits.narrow(0, 1, 1), {}, opt, alone)[0].item<int64_t>());
  }
  EXPECT_EQ(first, std::set<int64_t>{1});
  EXPECT_EQ(second.size(), 4u);
  auto gens = generators({1, 2});
  EXPECT_THROW(sample_next(logits, {}, opt, gens, {0.0}), Error);
}

TEST(Sampler, MaskedTokensAreNeverDrawnAndFrequenciesFollowTheFilter) {
  torch::manual_seed(9);
  auto row = torch::randn({1, 30});
  auto mask = torch::zeros({1, 30}, torch::kBool);
  for (int64_t id : {2, 5, 11, 17, 29}) mask[0][id] = true;
  SamplingOptions opt{0.8, 200, 1.0};
  auto gens = generators({42});
  std::vector<double> freq(30, 0);
  const int draws = 4000;
  for (int i = 0; i < draws; ++i) freq[size_t(sample_next(row, mask, opt, gens)[0].item<int64_t>())] += 1.0 / draws;
  auto masked = row.masked_fill(mask.logical_not(), -INFINITY)[0];
  auto p = to_vec(filtered_probabilities(masked, opt));
  for (int i = 0; i < 30; ++i) {
    if (!mask[0][i].item<bool>()) {
      EXPECT_EQ(freq[size_t(i)], 0) << i;
    }
    EXPECT_NEAR(freq[size_t(i)], p[size_t(i)], 0.03) << i;  // ~4 standard errors
  }
}

TEST(Sampler, RowsDrawFromTheirOwnGenerators) {
  torch::manual_seed(3);
  auto batch = torch::randn({4, 50});
  SamplingOptions opt{1.0, 0, 1.0};
  auto gens = generators({10, 11, 12, 13});
  auto alone = generators({12});
  auto other = generators({99, 12});
  auto reseeded = generators({10, 11, 12, 13});
  std::vector<int64_t> in_batch, by_itself, in_other, again;
  for (int step = 0; step < 40; ++step) {
    in_batch.push_back(sample_next(batch, {}, opt, gens)[2].item<int64_t>());
    by_itself.push_back(sample_next(batch.narrow(0, 2, 1), {}, opt, alone)[0].item<int64_t>());
    auto pair = torch::stack({torch::randn({50}), batch[2]});  // a different row beside it
    in_other.push_back(sample_next(pair, {}, opt, other)[1].item<int64_t>());
    again.push_back(sample_next(batch, {}, opt, reseeded)[2].item<int64_t>());
  }
  EXPECT_EQ(in_batch, by_itself);
  EXPECT_EQ(in_batch, in_other);
  EXPECT_EQ(in_batch, again);
  auto different = generators({5, 6, 7, 8});
  std::vector<int64_t> other_seed;
  for (int step = 0; step < 40; ++step) other_seed.push_back(sample_next(batch, {}, opt, different)[2].item<int64_t>());
  EXPECT_NE(in_batch, other_seed);
}

}  // namespace
}  // namespace mg
