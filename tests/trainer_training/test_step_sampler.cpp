// EpochSampler: the data position is a pure function of the step; ranks split each
// global batch without overlap; epochs are permutations drawn from (seed, epoch).
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <set>

#include "core/error.h"
#include "trainer/training/step_sampler.h"

namespace mg {
namespace {

SamplerOptions opts(int gb, int mb, int world, int rank, bool group = false) {
  SamplerOptions o;
  o.seed = 99;
  o.global_batch = gb;
  o.micro_batch = mb;
  o.world_size = world;
  o.rank = rank;
  o.group_by_length = group;
  return o;
}

TEST(EpochPermutation, IsADeterministicPermutationPerSeedAndEpoch) {
  auto p = epoch_permutation(1000, 5, 0);
  std::vector<int64_t> sorted = p;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int64_t> iota(1000);
  std::iota(iota.begin(), iota.end(), 0);
  EXPECT_EQ(sorted, iota);
  EXPECT_EQ(p, epoch_permutation(1000, 5, 0));
  EXPECT_NE(p, epoch_permutation(1000, 5, 1));
  EXPECT_NE(p, epoch_permutation(1000, 6, 0));
  EXPECT_NE(p, iota);
}

TEST(EpochSampler, RanksTakeEveryWthMicroBatchOfTheStep) {
  std::vector<int64_t> lengths(40, 10);
  EpochSampler all(lengths, opts(8, 2, 1, 0));
  EpochSampler r0(lengths, opts(8, 2, 2, 0)), r1(lengths, opts(8, 2, 2, 1));
  EXPECT_EQ(all.accumulation_steps(), 4);
  EXPECT_EQ(r0.accumulation_steps(), 2);
  for (int64_t step : {0, 3, 7}) {
    const auto g = all.step_examples(step);
    auto m0 = r0.rank_micro_batches(step), m1 = r1.rank_micro_batches(step);
    ASSERT_EQ(m0.size(), 2u);
    // The step is 4 micro-batches of 2: [g0 g1] [g2 g3] [g4 g5] [g6 g7]. One rank
    // takes them in order; of two ranks, rank r takes micro-batches r and r + 2.
    const auto m = all.rank_micro_batches(step);
    ASSERT_EQ(m.size(), 4u);
    for (int c = 0; c < 4; ++c) EXPECT_EQ(m[c], (std::vector<int64_t>{g[2 * c], g[2 * c + 1]}));
    EXPECT_EQ(m0[0], m[0]);
    EXPECT_EQ(m1[0], m[1]);
    EXPECT_EQ(m0[1], m[2]);
    EXPECT_EQ(m1[1], m[3]);
  }
}

TEST(EpochSampler, OneEpochVisitsEveryExampleOnce) {
  EpochSampler s(std::vector<int64_t>(24, 5), opts(8, 4, 1, 0));
  std::multiset<int64_t> seen;
  for (int64_t step = 0; step < 3; ++step)
    for (int64_t i : s.step_examples(step)) seen.insert(i);
  EXPECT_EQ(seen.size(), 24u);
  EXPECT_EQ(std::set<int64_t>(seen.begin(), seen.end()).size(), 24u);
  EXPECT_EQ(s.epoch_of_step(2), 0);
  EXPECT_EQ(s.epoch_of_step(3), 1);
}

TEST(EpochSampler, AStepStraddlesTwoEpochs) {
  // N = 10, global batch 4: step 2 is stream positions 8..11 = epoch 0 [8], [9] and
  // epoch 1 [0], [1].
  EpochSampler s(std::vector<int64_t>(10, 5), opts(4, 2, 1, 0));
  const auto e0 = epoch_permutation(10, 99, 0), e1 = epoch_permutation(10, 99, 1);
  EXPECT_EQ(s.step_examples(2), (std::vector<int64_t>{e0[8], e0[9], e1[0], e1[1]}));
  // Pure function of the step: asking again (or out of order) gives the same.
  EXPECT_EQ(s.step_examples(0), (std::vector<int64_t>{e0[0], e0[1], e0[2], e0[3]}));
  EXPECT_EQ(s.step_examples(2), (std::vector<int64_t>{e0[8], e0[9], e1[0], e1[1]}));
}

TEST(EpochSampler, LengthGroupingSortsTheSameSet) {
  std::vector<int64_t> lengths(32);
  for (size_t i = 0; i < lengths.size(); ++i) lengths[i] = int64_t((i * 7) % 13);
  EpochSampler plain(lengths, opts(16, 4, 1, 0)), grouped(lengths, opts(16, 4, 1, 0, true));
  auto a = plain.step_examples(1), b = grouped.step_examples(1);
  EXPECT_EQ(std::multiset<int64_t>(a.begin(), a.end()), std::multiset<int64_t>(b.begin(), b.end()));
  for (size_t i = 1; i < b.size(); ++i) EXPECT_GE(lengths[b[i - 1]], lengths[b[i]]);
}

TEST(EpochSampler, RejectsAGlobalBatchNotDivisibleByMicroTimesRanks) {
  try {
    EpochSampler s(std::vector<int64_t>(10, 5), opts(7, 2, 2, 0));
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    EXPECT_EQ(e.field_name(), "finetune.global_batch");
    EXPECT_NE(std::string(e.what()).find("4 or 8"), std::string::npos) << e.what();
  }
  EXPECT_EQ(accumulation_steps_for(256, 4, 2), 32);
}

TEST(EpochSampler, RejectsAnEmptySplit) {
  EXPECT_THROW(EpochSampler(std::vector<int64_t>{}, opts(4, 2, 1, 0)), Error);
}

}  // namespace
}  // namespace mg
