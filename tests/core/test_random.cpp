// Seeded streams: keyed streams are reproducible and unrelated, draws stay in range,
// and the values are splitmix64's published ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "core/random.h"

namespace mg {
namespace {

TEST(SplitMix64, MatchesThePublishedSequence) {
  // splitmix64 seeded with 0: the first outputs of the reference C implementation.
  SplitMix64 r(0);
  EXPECT_EQ(r.next(), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(r.next(), 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(r.next(), 0x06c45d188009454fULL);
}

TEST(SplitMix64, KeyedStreamsAreReproducibleAndDistinct) {
  SplitMix64 a(5, {1, 2}), b(5, {1, 2}), c(5, {2, 1}), d(6, {1, 2});
  const uint64_t x = a.next();
  EXPECT_EQ(x, b.next());
  EXPECT_NE(x, c.next());
  EXPECT_NE(x, d.next());
  EXPECT_EQ(seed_for(9, {3}), seed_for(9, {3}));
  EXPECT_NE(seed_for(9, {3}), seed_for(9, {3, 0}));
}

TEST(SplitMix64, DrawsStayInRangeAndCoverIt) {
  SplitMix64 r(7);
  std::set<int64_t> seen;
  for (int i = 0; i < 2000; ++i) {
    EXPECT_LT(r.below(7), 7u);
    const int64_t v = r.between(3, 5);
    EXPECT_TRUE(v >= 3 && v <= 5);
    seen.insert(v);
    const double u = r.uniform(-1.0, 2.0);
    EXPECT_TRUE(u >= -1.0 && u < 2.0);
  }
  EXPECT_EQ(seen.size(), 3u);
}

TEST(SplitMix64, ShuffledRangeIsAPermutation) {
  SplitMix64 r(11), again(11);
  std::vector<int64_t> p = shuffled_range(1000, r);
  EXPECT_EQ(p, shuffled_range(1000, again));
  std::vector<int64_t> sorted = p;
  std::sort(sorted.begin(), sorted.end());
  for (int64_t i = 0; i < 1000; ++i) EXPECT_EQ(sorted[size_t(i)], i);
  EXPECT_NE(p, sorted);
  EXPECT_TRUE(shuffled_range(0, r).empty());
}

}  // namespace
}  // namespace mg
