#pragma once
// Seeded random streams for every random choice of the project (data order, windows,
// conditions, the synthetic dataset, dropout seeds). splitmix64 (Steele, Lea & Flood,
// 2014) is fully specified, unlike std:: engines' distributions, so a seed gives the
// same numbers with every compiler and standard library. A stream for a purpose is
// derived by keying the run seed with what it is for (stream id, epoch, example, rank,
// step), so a choice never depends on the order in which other choices are made.
#include <cstdint>
#include <initializer_list>
#include <vector>

namespace mg {

// The splitmix64 output function: a bijection that spreads a 64-bit value.
uint64_t splitmix64_mix(uint64_t z);

// A seed derived from `seed` and a key: unrelated keys give unrelated seeds.
uint64_t seed_for(uint64_t seed, std::initializer_list<uint64_t> key);

class SplitMix64 {
 public:
  // A stream whose state is `state` as given.
  explicit SplitMix64(uint64_t state) : state_(state) {}
  // The stream of seed_for(seed, key).
  SplitMix64(uint64_t seed, std::initializer_list<uint64_t> key) : state_(seed_for(seed, key)) {}

  uint64_t next();
  // Uniform in [0, n), n > 0, without modulo bias (the top partial block is rejected).
  uint64_t below(uint64_t n);
  // Uniform in [lo, hi], lo <= hi.
  int64_t between(int64_t lo, int64_t hi) { return lo + int64_t(below(uint64_t(hi - lo) + 1)); }
  // Uniform in [lo, hi) with 53 random bits.
  double uniform(double lo, double hi);

 private:
  uint64_t state_;
};

// 0..n-1 in the order of a Fisher-Yates shuffle drawn from `rng`.
std::vector<int64_t> shuffled_range(int64_t n, SplitMix64& rng);

// The order in which a training recipe visits n examples in epoch `epoch`: one
// permutation per (seed, epoch), so a data position is a pure function of the step.
std::vector<int64_t> epoch_permutation(int64_t n, uint64_t seed, int64_t epoch);

}  // namespace mg
