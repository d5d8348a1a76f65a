#include "trainer/finetune/flat_lora.h"

#include "core/error.h"

namespace mg {

namespace {
// A host view of n floats at p with `shape` (no copy, no ownership).
torch::Tensor host_view(const float* p, const std::vector<int64_t>& shape) {
  return torch::from_blob(const_cast<float*>(p), shape, torch::kFloat32);
}
}  // namespace

FlatLora::FlatLora(std::vector<std::pair<std::string, torch::Tensor>> params) {
  if (params.empty()) throw internal_error("the model has no LoRA parameters to train");
  for (auto& [name, t] : params) {
    if (t.scalar_type() != torch::kFloat32)
      throw internal_error("LoRA parameter " + name + " is not float32");
    Slot s;
    s.name = name;
    s.param = t;
    s.shape = t.sizes().vec();
    s.offset = size_;
    s.numel = size_t(t.numel());
    size_ += s.numel;
    slots_.push_back(std::move(s));
  }
}

void FlatLora::read_params(float* dst) const {
  torch::NoGradGuard no_grad;
  for (const auto& s : slots_) host_view(dst + s.offset, s.shape).copy_(s.param);
}

void FlatLora::write_params(const float* src) {
  torch::NoGradGuard no_grad;
  for (auto& s : slots_) s.param.copy_(host_view(src + s.offset, s.shape));
}

void FlatLora::read_grads(float* dst) const {
  torch::NoGradGuard no_grad;
  for (const auto& s : slots_) {
    torch::Tensor view = host_view(dst + s.offset, s.shape);
    const torch::Tensor& g = s.param.grad();
    if (g.defined()) view.copy_(g);
    else view.zero_();
  }
}

void FlatLora::zero_grads() {
  torch::NoGradGuard no_grad;
  for (auto& s : slots_)
    if (s.param.mutable_grad().defined()) s.param.mutable_grad().zero_();
}

}  // namespace mg
