// One-pass AdamW (see the header for why and for the operations).
#include "trainer/training/fused_adamw.h"

#include <ATen/Parallel.h>

#include <cmath>

namespace mg {
namespace {

// Compiled per CPU level and picked at load time; the loop vectorises (fma, sqrt and the
// division have vector forms that round exactly like their scalar ones). The file's own
// options (trainer/training/CMakeLists.txt): -O3 vectorises the loop, -fno-math-errno lets
// sqrt be an instruction, -ffp-contract=off keeps the compiler from fusing a multiply and
// an add that torch's kernels round separately.
#if defined(__x86_64__)
#define MG_ADAMW_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define MG_ADAMW_CLONES
#endif
MG_ADAMW_CLONES
void update(float* __restrict p, const float* __restrict g, float* __restrict m, float* __restrict v,
            int64_t n, AdamWConstants c) {
  for (int64_t i = 0; i < n; ++i) {
    const float gi = g[i];
    const float mi = std::fma(gi, c.one_minus_beta1, m[i] * c.beta1);
    const float vi = std::fma(c.one_minus_beta2 * gi, gi, v[i] * c.beta2);
    m[i] = mi;
    v[i] = vi;
    p[i] = p[i] * c.decay + (c.neg_step * mi) / (std::sqrt(vi) / c.sqrt_bias2 + c.eps);
  }
}

// Elements per parallel chunk: torch's own grain (at::internal::GRAIN_SIZE), below which
// a second thread costs more than it saves on a memory-bound loop.
constexpr int64_t kGrain = 32768;

}  // namespace

void fused_adamw(float* p, const float* g, float* m, float* v, int64_t n, const AdamWConstants& c) {
  at::parallel_for(0, n, kGrain, [&](int64_t b, int64_t e) { update(p + b, g + b, m + b, v + b, e - b, c); });
}

}  // namespace mg
