#include "core/random.h"

#include <cstddef>
#include <numeric>
#include <utility>

namespace mg {

namespace {
constexpr uint64_t kGolden = 0x9e3779b97f4a7c15ULL;  // the splitmix64 increment
}

uint64_t splitmix64_mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

uint64_t seed_for(uint64_t seed, std::initializer_list<uint64_t> key) {
  uint64_t s = splitmix64_mix(seed);
  for (uint64_t k : key) s = splitmix64_mix(s ^ splitmix64_mix(k + kGolden));
  return s;
}

uint64_t SplitMix64::next() {
  state_ += kGolden;
  return splitmix64_mix(state_);
}

uint64_t SplitMix64::below(uint64_t n) {
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  uint64_t x;
  do x = next();
  while (x >= limit);
  return x % n;
}

double SplitMix64::uniform(double lo, double hi) {
  return lo + (hi - lo) * double(next() >> 11) * 0x1.0p-53;
}

std::vector<int64_t> shuffled_range(int64_t n, SplitMix64& rng) {
  std::vector<int64_t> v(size_t(n > 0 ? n : 0));
  std::iota(v.begin(), v.end(), int64_t(0));
  for (int64_t i = n - 1; i > 0; --i) std::swap(v[size_t(i)], v[rng.below(uint64_t(i) + 1)]);
  return v;
}

std::vector<int64_t> epoch_permutation(int64_t n, uint64_t seed, int64_t epoch) {
  SplitMix64 rng(seed, {uint64_t(epoch)});
  return shuffled_range(n, rng);
}

}  // namespace mg
