#pragma once
// y = x W^T for a handful of rows (token-by-token decoding): x (M, K), W (N, K) row-major
// float32, y (M, N), M small. Why not the BLAS: OpenBLAS's sgemv runs well below memory
// bandwidth, while streaming W at memory bandwidth is several times faster (bench/README.md),
// and decoding is nothing but streaming every weight once per token. The kernel splits N
// over threads and reads each weight row once for all M rows (AVX2+FMA when the CPU has
// them, portable code otherwise). It is the fast path of a per-CPU kernel choice
// (trainer/runtime/kernel_choice.h): where it does not beat the BLAS, frozen products keep
// torch::linear.
#include <cstdint>

namespace mg {

// Rows at or below which decode_gemv beats the BLAS (above, the GEMM's reuse of W wins).
constexpr int64_t kDecodeGemvMaxRows = 4;

void decode_gemv(const float* x, int64_t M, int64_t K, const float* W, int64_t N, float* y);

// Whether decode_gemv beats torch::linear on this CPU: one row through a 2048 x 2048
// float32 weight (memory-bound, as decoding is), timed once per CPU model and cached.
bool decode_gemv_pays();

}  // namespace mg
