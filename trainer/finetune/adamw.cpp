#include "trainer/finetune/adamw.h"

#include <cmath>
#include <cstring>

#include "core/error.h"

namespace mg {

AdamW::AdamW(size_t n, AdamWOptions options) : o_(options), m_(n, 0.0f), v_(n, 0.0f) {}

void AdamW::step(float* params, const float* grads, double lr) {
  ++t_;
  const float decay = float(1.0 - lr * o_.weight_decay);
  const float b1 = float(o_.beta1), b2 = float(o_.beta2);
  const float one_b1 = float(1.0 - o_.beta1), one_b2 = float(1.0 - o_.beta2);
  const double bc1 = 1.0 - std::pow(o_.beta1, double(t_));
  const double bc2 = 1.0 - std::pow(o_.beta2, double(t_));
  const float step_size = float(lr / bc1);
  const float inv_sqrt_bc2 = float(1.0 / std::sqrt(bc2));
  const float eps = float(o_.eps);
  float* m = m_.data();
  float* v = v_.data();
  const size_t n = m_.size();
  for (size_t i = 0; i < n; ++i) {
    const float g = grads[i];
    params[i] *= decay;
    m[i] = b1 * m[i] + one_b1 * g;
    v[i] = b2 * v[i] + one_b2 * g * g;
    params[i] -= step_size * m[i] / (std::sqrt(v[i]) * inv_sqrt_bc2 + eps);
  }
}

void AdamW::restore(int64_t steps_taken, const float* exp_avg, const float* exp_avg_sq, size_t n) {
  if (n != m_.size())
    throw bad_input("optimizer state has " + std::to_string(n) + " values, the adapter has " +
                    std::to_string(m_.size()))
        .hint("the checkpoint was made with different LoRA settings");
  t_ = steps_taken;
  std::memcpy(m_.data(), exp_avg, n * sizeof(float));
  std::memcpy(v_.data(), exp_avg_sq, n * sizeof(float));
}

double l2_norm(const float* a, size_t n) {
  double s = 0.0;
  for (size_t i = 0; i < n; ++i) s += double(a[i]) * double(a[i]);
  return std::sqrt(s);
}

void scale(float* a, size_t n, float s) {
  for (size_t i = 0; i < n; ++i) a[i] *= s;
}

}  // namespace mg
