#include "trainer/training/flat_gradients.h"

#include <cmath>

#include "core/error.h"

namespace mg {

namespace {
// A host view of `shape` floats at p (no copy, no ownership).
torch::Tensor host_view(const float* p, const std::vector<int64_t>& shape) {
  return torch::from_blob(const_cast<float*>(p), shape, torch::kFloat32);
}
}  // namespace

FlatGradients::FlatGradients(std::vector<std::pair<std::string, torch::Tensor>> params) {
  if (params.empty()) throw internal_error("no trainable parameters");
  for (auto& [name, t] : params) {
    if (t.scalar_type() != torch::kFloat32) throw internal_error("trainable parameter " + name + " is not float32");
    slots_.push_back({t, t.sizes().vec(), size_});
    size_ += size_t(t.numel());
  }
}

void FlatGradients::gather(float* dst) const {
  torch::NoGradGuard no_grad;
  for (const auto& s : slots_) {
    torch::Tensor view = host_view(dst + s.offset, s.shape);
    const torch::Tensor& g = s.param.grad();
    if (g.defined()) view.copy_(g);
    else view.zero_();
  }
}

void FlatGradients::scatter(const float* src) {
  torch::NoGradGuard no_grad;
  for (auto& s : slots_) {
    torch::Tensor& g = s.param.mutable_grad();
    if (!g.defined()) g = torch::zeros_like(s.param);
    g.copy_(host_view(src + s.offset, s.shape));
  }
}

void FlatGradients::zero() {
  torch::NoGradGuard no_grad;
  for (auto& s : slots_)
    if (s.param.grad().defined()) s.param.mutable_grad().zero_();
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
