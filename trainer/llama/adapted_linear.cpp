// AdaptedLinear: a frozen projection with an optional LoRA side branch (PEFT math).
#include <cmath>

#include "core/error.h"
#include "trainer/llama/decode_gemv.h"
#include "trainer/llama/llama_model.h"
#include "trainer/runtime/torch_draws.h"

namespace mg {

torch::Tensor frozen_linear(const torch::Tensor& x, const torch::Tensor& w) {
  const int64_t K = w.size(1), rows = K > 0 ? x.numel() / K : 0;
  const bool no_autograd = !torch::GradMode::is_enabled() || (!x.requires_grad() && !w.requires_grad());
  if (!no_autograd || rows < 1 || rows > kDecodeGemvMaxRows || !x.device().is_cpu() ||
      x.scalar_type() != torch::kFloat32 || w.scalar_type() != torch::kFloat32 || !w.is_contiguous() ||
      !decode_gemv_pays())
    return torch::linear(x, w);
  const torch::Tensor xc = x.contiguous();
  std::vector<int64_t> shape = x.sizes().vec();
  shape.back() = w.size(0);
  torch::Tensor y = torch::empty(shape, x.options());
  decode_gemv(xc.data_ptr<float>(), rows, K, w.data_ptr<float>(), w.size(0), y.data_ptr<float>());
  return y;
}

AdaptedLinear::AdaptedLinear(torch::Tensor weight) : weight_(std::move(weight)) {
  weight_.set_requires_grad(false);
}

void AdaptedLinear::add_lora(int64_t rank, double alpha, double dropout, torch::ScalarType dtype,
                             at::Generator& gen) {
  if (has_lora()) throw internal_error("LoRA added twice to one projection");
  const int64_t out = weight_.size(0), in = weight_.size(1);
  // kaiming_uniform_(a = sqrt(5)) on (r, in): gain sqrt(2 / (1 + a^2)) = sqrt(1/3),
  // bound = gain * sqrt(3 / fan_in) = 1 / sqrt(in).
  const double bound = 1.0 / std::sqrt(double(in));
  torch::Tensor a = torch::empty({rank, in}, torch::kFloat64).uniform_(-bound, bound, gen);
  lora_a_ = register_parameter("lora_A", a.to(weight_.device(), dtype));
  lora_b_ = register_parameter("lora_B", torch::zeros({out, rank}, torch::dtype(dtype).device(weight_.device())));
  scale_ = alpha / double(rank);
  dropout_ = dropout;
}

torch::Tensor AdaptedLinear::forward(const torch::Tensor& x) {
  torch::Tensor y = merged_.defined() ? frozen_product(x, merged_) : frozen_product(x, weight_, scales_);
  if (!has_lora() || merged()) return y;
  torch::Tensor xl = x.to(lora_a_.scalar_type());
  if (dropout_ > 0 && is_training()) xl = train_dropout(xl, dropout_);
  torch::Tensor delta = torch::linear(torch::linear(xl, lora_a_), lora_b_).mul(scale_);
  return y + delta.to(y.scalar_type());
}

torch::Tensor AdaptedLinear::effective_weight() const {
  torch::NoGradGuard no_grad;
  if (quantized()) {
    torch::Tensor w = weight_.to(torch::kFloat32).mul_(scales_.unsqueeze(1));
    return has_lora() ? w.add_(torch::mm(lora_b_, lora_a_).mul(scale_).to(torch::kFloat32)) : w;
  }
  if (!has_lora()) return weight_;
  const auto wide = lora_a_.scalar_type();
  return (weight_.to(wide) + torch::mm(lora_b_, lora_a_).mul(scale_)).to(weight_.scalar_type());
}

void AdaptedLinear::merge() {
  if (has_lora() && !merged() && !quantized()) merged_ = effective_weight();
}

void AdaptedLinear::quantize_int8() {
  if (quantized()) return;
  if (merged()) throw internal_error("quantize_int8 of a merged projection");
  auto [codes, scales] = quantize_int8_rows(weight_);
  weight_ = codes;
  scales_ = scales;
}

void AdaptedLinear::unmerge() { merged_ = torch::Tensor(); }

}  // namespace mg
