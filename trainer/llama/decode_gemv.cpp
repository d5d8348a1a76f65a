// decode_gemv: memory-bound small-M matrix product (see the header for why).
#include "trainer/llama/decode_gemv.h"

#include <ATen/Parallel.h>
#include <immintrin.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <functional>

#include "trainer/runtime/kernel_choice.h"

namespace mg {
namespace {

// Weight elements per parallel task (4 MB of float32): waking a second intra-op thread costs
// about as much as streaming a few MB, so a 512 x 512 projection runs on one thread and the
// vocabulary head on all of them.
constexpr int64_t kGrainElements = int64_t(1) << 20;

void rows_portable(const float* x, int64_t M, int64_t K, const float* W, int64_t n0, int64_t n1, int64_t N,
                   float* y) {
  for (int64_t n = n0; n < n1; ++n) {
    const float* w = W + n * K;
    for (int64_t m = 0; m < M; ++m) {
      const float* xm = x + m * K;
      float acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};  // 8 independent sums: vectorisable, no fast-math
      int64_t k = 0;
      for (; k + 8 <= K; k += 8)
        for (int j = 0; j < 8; ++j) acc[j] += xm[k + j] * w[k + j];
      float s = ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]));
      for (; k < K; ++k) s += xm[k] * w[k];
      y[m * N + n] = s;
    }
  }
}

__attribute__((target("avx2,fma"))) float hsum(__m256 v) {
  __m128 s = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  s = _mm_add_ps(s, _mm_movehl_ps(s, s));
  s = _mm_add_ss(s, _mm_movehdup_ps(s));
  return _mm_cvtss_f32(s);
}

// One weight row at a time, all M inputs against it: W is read exactly once.
__attribute__((target("avx2,fma"))) void rows_avx2(const float* x, int64_t M, int64_t K, const float* W,
                                                   int64_t n0, int64_t n1, int64_t N, float* y) {
  for (int64_t n = n0; n < n1; ++n) {
    const float* w = W + n * K;
    if (n + 2 < n1) _mm_prefetch(reinterpret_cast<const char*>(w + 2 * K), _MM_HINT_T0);
    for (int64_t m = 0; m < M; ++m) {
      const float* xm = x + m * K;
      __m256 a0 = _mm256_setzero_ps(), a1 = _mm256_setzero_ps();
      int64_t k = 0;
      for (; k + 16 <= K; k += 16) {
        a0 = _mm256_fmadd_ps(_mm256_loadu_ps(xm + k), _mm256_loadu_ps(w + k), a0);
        a1 = _mm256_fmadd_ps(_mm256_loadu_ps(xm + k + 8), _mm256_loadu_ps(w + k + 8), a1);
      }
      float s = hsum(_mm256_add_ps(a0, a1));
      for (; k < K; ++k) s += xm[k] * w[k];
      y[m * N + n] = s;
    }
  }
}

bool has_avx2_fma() {
  static const bool yes = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return yes;
}

}  // namespace

void decode_gemv(const float* x, int64_t M, int64_t K, const float* W, int64_t N, float* y) {
  const bool avx2 = has_avx2_fma();
  const int64_t grain_rows = std::max<int64_t>(1, kGrainElements / std::max<int64_t>(1, M * K));
  at::parallel_for(0, N, grain_rows, [&](int64_t n0, int64_t n1) {
    if (avx2) rows_avx2(x, M, K, W, n0, n1, N, y);
    else rows_portable(x, M, K, W, n0, n1, N, y);
  });
}

bool decode_gemv_pays() {
  static const bool pays = use_fast_kernel("decode_gemv/2", [] {
    torch::NoGradGuard no_grad;
    const int64_t K = 2048, N = 2048;
    // Constant operands: the time does not depend on the values, and drawing them would
    // move the global generator, so that a process's results would depend on the cache.
    torch::Tensor x = torch::full({1, K}, 0.5), w = torch::full({N, K}, 0.01), y = torch::empty({1, N});
    const auto best = [](const std::function<void()>& f) {
      f();
      double t = 1e30;
      for (int i = 0; i < 5; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        f();
        t = std::min(t, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
      return t;
    };
    KernelTimes t;
    t.portable_s = best([&] { y = torch::linear(x, w); });
    t.fast_s = best([&] { decode_gemv(x.data_ptr<float>(), 1, K, w.data_ptr<float>(), N, y.data_ptr<float>()); });
    return t;
  });
  return pays;
}

}  // namespace mg
