// Conditions (docs/method.md#tasks-and-conditions): first/last N codes, key = K uniform in [3,5] positions
// without replacement in temporal order, in-between = first + last; seeded draws.
#include <map>
#include <set>

#include "dataprep/instruct/conditions.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

const std::vector<int16_t> kCodes = {10, 11, 12, 13, 14, 15, 16, 17, 18, 19};

std::vector<int16_t> cond(TaskKind t, const InstructOptions& o, uint64_t seed = 1,
                          size_t length = kCodes.size()) {
  SplitMix64 rng(seed, {7});
  return choose_condition(t, kCodes.data(), length, o, rng);
}

TEST(Conditions, ReferenceDefaults) {
  InstructOptions o;
  EXPECT_TRUE(cond(TaskKind::T2M, o).empty());
  EXPECT_EQ(cond(TaskKind::Init, o), std::vector<int16_t>{10});
  EXPECT_EQ(cond(TaskKind::Last, o), std::vector<int16_t>{19});
  EXPECT_EQ(cond(TaskKind::Inbetween, o), (std::vector<int16_t>{10, 19}));
}

TEST(Conditions, FirstAndLastN) {
  InstructOptions o;
  o.init_codes = 3;
  o.last_codes = 2;
  EXPECT_EQ(cond(TaskKind::Init, o), (std::vector<int16_t>{10, 11, 12}));
  EXPECT_EQ(cond(TaskKind::Last, o), (std::vector<int16_t>{18, 19}));
  EXPECT_EQ(cond(TaskKind::Inbetween, o), (std::vector<int16_t>{10, 11, 12, 18, 19}));
  // Capped at the sequence length.
  EXPECT_EQ(cond(TaskKind::Init, o, 1, 2), (std::vector<int16_t>{10, 11}));
}

// predict: the first round(f L) codes, f uniform in [predict_min, predict_max], between 1
// and L - 1; m2t: the whole sequence; inbetween_notext as inbetween.
TEST(Conditions, PredictPrefixAndWholeMotion) {
  InstructOptions o;
  std::map<size_t, int> sizes;
  for (uint64_t seed = 0; seed < 400; ++seed) {
    const std::vector<int16_t> c = cond(TaskKind::Predict, o, seed);
    ASSERT_FALSE(c.empty());
    EXPECT_TRUE(std::equal(c.begin(), c.end(), kCodes.begin()));
    ++sizes[c.size()];
    EXPECT_EQ(cond(TaskKind::PredictNoText, o, seed), c);  // the same draw
  }
  // f in [0.2, 0.4] of 10 codes: 2, 3 or 4 codes, each drawn.
  EXPECT_EQ(sizes.size(), 3u);
  EXPECT_TRUE(sizes.count(2) && sizes.count(3) && sizes.count(4));
  o.predict_min = 0.05, o.predict_max = 0.9;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    EXPECT_GE(cond(TaskKind::Predict, o, seed, 2).size(), 1u);
    EXPECT_LE(cond(TaskKind::Predict, o, seed, 2).size(), 1u);  // at most L - 1
  }
  EXPECT_EQ(cond(TaskKind::Predict, o, 1, 1), std::vector<int16_t>{10});
  EXPECT_EQ(cond(TaskKind::M2T, o), kCodes);
  EXPECT_EQ(cond(TaskKind::InbetweenNoText, o), cond(TaskKind::Inbetween, o));
}

TEST(Conditions, KeyPositionsAreUniformSortedAndDistinct) {
  std::map<size_t, int> sizes;
  std::vector<int> hits(10, 0);
  for (uint64_t seed = 0; seed < 3000; ++seed) {
    SplitMix64 rng(seed, {1});
    std::vector<size_t> p = sample_key_positions(10, 3, 5, rng);
    ++sizes[p.size()];
    for (size_t i = 1; i < p.size(); ++i) ASSERT_LT(p[i - 1], p[i]);
    for (size_t i : p) ++hits[i];
  }
  ASSERT_EQ(sizes.size(), 3u);  // K takes exactly 3, 4, 5
  for (auto [k, n] : sizes) {
    EXPECT_GE(k, 3u);
    EXPECT_LE(k, 5u);
    EXPECT_NEAR(n, 1000, 120) << "K=" << k;
  }
  // Each position appears with probability E[K]/L = 0.4: 1200 of 3000, endpoints included.
  for (int h : hits) EXPECT_NEAR(h, 1200, 150);
}

TEST(Conditions, KeyCodesFollowPositionsAndSeed) {
  InstructOptions o;
  std::vector<int16_t> a = cond(TaskKind::Key, o, 42), b = cond(TaskKind::Key, o, 42);
  EXPECT_EQ(a, b);
  for (size_t i = 1; i < a.size(); ++i) EXPECT_LT(a[i - 1], a[i]);  // kCodes is increasing
  std::set<std::vector<int16_t>> distinct;
  for (uint64_t s = 0; s < 20; ++s) distinct.insert(cond(TaskKind::Key, o, s));
  EXPECT_GT(distinct.size(), 10u);
  // Fewer codes than K: all of them.
  EXPECT_EQ(cond(TaskKind::Key, o, 3, 2), (std::vector<int16_t>{10, 11}));
}

}  // namespace
}  // namespace mg
