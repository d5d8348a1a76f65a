#pragma once
// AdamW (Loshchilov & Hutter; the update of torch.optim.AdamW) over flat fp32 buffers:
// the trainable parameters, their gradients and both moments are each one contiguous
// array of n floats, so the optimizer never allocates and never sees the model.
//   p <- p * (1 - lr * wd)
//   m <- b1 m + (1 - b1) g            v <- b2 v + (1 - b2) g^2
//   p <- p - lr / (1 - b1^t) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)
// Weight decay applies to every trainable parameter (the reference's choice).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mg {

struct AdamWOptions {
  double beta1 = 0.9, beta2 = 0.999, eps = 1e-8, weight_decay = 0.01;
};

class AdamW {
 public:
  AdamW(size_t n, AdamWOptions options);

  // One update of params[0..n) with grads[0..n) at learning rate lr.
  void step(float* params, const float* grads, double lr);

  size_t size() const { return m_.size(); }
  int64_t steps_taken() const { return t_; }
  const std::vector<float>& exp_avg() const { return m_; }      // (n) first moment
  const std::vector<float>& exp_avg_sq() const { return v_; }   // (n) second moment
  // Restores a saved state; throws mg::Error (BadInput) when the sizes differ.
  void restore(int64_t steps_taken, const float* exp_avg, const float* exp_avg_sq, size_t n);

 private:
  AdamWOptions o_;
  std::vector<float> m_;  // (n)
  std::vector<float> v_;  // (n)
  int64_t t_ = 0;
};

// L2 norm of a[0..n), accumulated in double (order fixed: bit-reproducible).
double l2_norm(const float* a, size_t n);
// a[i] *= s.
void scale(float* a, size_t n, float s);

}  // namespace mg
