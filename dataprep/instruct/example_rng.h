#pragma once
// Random choices of the instruction builder. Each example draws from its own generator,
// keyed by (seed, codes sequence, task, caption, purpose), so a choice depends only on
// what it is for — not on the order examples are built in, the thread that builds them,
// or which other tasks are enabled. splitmix64 (Steele et al., 2014) is fully specified,
// unlike std::uniform_int_distribution, so the same seed gives the same file with any
// standard library.
#include <cstdint>
#include <initializer_list>

namespace mg {

class ExampleRng {
 public:
  // Mixes the seed with every key word; different keys give unrelated streams.
  ExampleRng(uint64_t seed, std::initializer_list<uint64_t> key);
  uint64_t next();
  // Uniform in [0, n), n > 0, without modulo bias (rejection sampling).
  uint64_t below(uint64_t n);
  // Uniform in [lo, hi], lo <= hi.
  int64_t between(int64_t lo, int64_t hi) { return lo + int64_t(below(uint64_t(hi - lo) + 1)); }

 private:
  uint64_t state_;
};

// What a draw is for; part of the key.
enum class Draw : uint64_t { Caption = 1, Condition = 2 };

}  // namespace mg
