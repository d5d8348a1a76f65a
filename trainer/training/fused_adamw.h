#pragma once
// AdamW's update of one float32 CPU tensor in one pass over its parameter, gradient and
// moments. Why: AdamW::step's five torch ops (adamw.h) read and write each tensor about 20
// times and allocate two temporaries, a large share of the paper-size VQ-VAE's training
// step (bench/README.md#vq-vae-training-step). This reads four arrays and writes three,
// with the float operations of those torch ops element for element, so the result is the
// same bits where AdamW::fused_on_this_cpu() says so (docs/architecture.md#fused-adamw).
#include <cstdint>

namespace mg {

// The update's constants as torch's float kernels see them (each double cast to float).
struct AdamWConstants {
  float decay;  // 1 - lr * weight_decay
  float beta1, one_minus_beta1, beta2, one_minus_beta2;
  float sqrt_bias2;  // sqrt(1 - beta2^t)
  float eps;
  float neg_step;  // -lr / (1 - beta1^t)
};

// For every i < n:
//   m = fma(g, 1 - b1, m * b1)             (add_ with alpha: torch's vectorised fmadd)
//   v = fma((1 - b2) * g, g, v * b2)       (addcmul_)
//   p = p * decay + (neg_step * m) / (sqrt(v) / sqrt_bias2 + eps)   (mul_, addcdiv_)
// Parallel over the intra-op threads; no two arrays may overlap.
void fused_adamw(float* p, const float* g, float* m, float* v, int64_t n, const AdamWConstants& c);

}  // namespace mg
