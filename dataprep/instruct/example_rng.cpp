#include "dataprep/instruct/example_rng.h"

namespace mg {
namespace {

uint64_t mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

}  // namespace

ExampleRng::ExampleRng(uint64_t seed, std::initializer_list<uint64_t> key) : state_(mix(seed)) {
  for (uint64_t k : key) state_ = mix(state_ ^ mix(k + 0x9e3779b97f4a7c15ULL));
}

uint64_t ExampleRng::next() {
  state_ += 0x9e3779b97f4a7c15ULL;
  return mix(state_);
}

uint64_t ExampleRng::below(uint64_t n) {
  // Reject the top partial block so every residue is equally likely.
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  uint64_t x;
  do x = next();
  while (x >= limit);
  return x % n;
}

}  // namespace mg
