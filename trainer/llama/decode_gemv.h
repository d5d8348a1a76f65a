#pragma once
// y = x W^T for a handful of rows (token-by-token decoding): x (M, K), W (N, K) row-major
// float32, y (M, N), M small. Why not the BLAS: OpenBLAS's sgemv runs well below memory
// bandwidth, while streaming W at memory bandwidth is several times faster (bench/README.md),
// and decoding is nothing but streaming every weight once per token. The kernel splits N
// over threads and reads each weight row once for all M rows (AVX2+FMA when the CPU has
// them, portable code otherwise).
#include <cstdint>

namespace mg {

// Rows at or below which decode_gemv beats the BLAS (above, the GEMM's reuse of W wins).
constexpr int64_t kDecodeGemvMaxRows = 4;

void decode_gemv(const float* x, int64_t M, int64_t K, const float* W, int64_t N, float* y);

}  // namespace mg
