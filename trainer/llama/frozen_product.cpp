// frozen_product: y = x W^T for a frozen weight held in another dtype or as int8 with
// per-row scales (llama_model.h).
//
// Why a function of its own: torch::linear(x, W.to(dtype)) keeps the cast copy for the
// backward, so a bf16 base computed in float32 holds a float32 copy of every projection
// from its forward to its backward — 2x the weights at 7B, more than the base itself.
// Here the backward casts (dequantizes) again and only the stored tensor is kept.
#include "trainer/llama/llama_model.h"

namespace mg {
namespace {

using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

// `scales` undefined or empty: no scales.
torch::Tensor weight_as(const torch::Tensor& w, const torch::Tensor& scales, torch::ScalarType dt) {
  torch::Tensor c = w.to(dt);
  return scales.defined() && scales.numel() > 0 ? c.mul_(scales.to(dt).unsqueeze(1)) : c;
}

struct FrozenProduct : torch::autograd::Function<FrozenProduct> {
  // A Function's tensor inputs must be defined: "no scales" is an empty tensor here.
  static torch::Tensor forward(AutogradContext* ctx, const torch::Tensor& x, const torch::Tensor& w,
                               const torch::Tensor& scales) {
    ctx->save_for_backward({w, scales});
    return torch::linear(x, weight_as(w, scales, x.scalar_type()));
  }
  static variable_list backward(AutogradContext* ctx, variable_list grad_out) {
    const variable_list saved = ctx->get_saved_variables();
    const torch::Tensor& g = grad_out[0];
    return {torch::matmul(g, weight_as(saved[0], saved[1], g.scalar_type())), torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

torch::Tensor frozen_product(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& scales) {
  if (!scales.defined() && w.scalar_type() == x.scalar_type()) return frozen_linear(x, w);
  if (torch::GradMode::is_enabled() && x.requires_grad() && !w.requires_grad())
    return FrozenProduct::apply(x, w, scales.defined() ? scales : torch::empty({0}, torch::kFloat32));
  return frozen_linear(x, weight_as(w, scales, x.scalar_type()));
}

std::pair<torch::Tensor, torch::Tensor> quantize_int8_rows(const torch::Tensor& w) {
  torch::NoGradGuard no_grad;
  const torch::Tensor wf = w.to(torch::kFloat32);
  // absmax per output row; an all-zero row keeps scale 1 (its codes are 0 either way)
  torch::Tensor scale = wf.abs().amax(1).div_(127.0);
  scale.masked_fill_(scale.eq(0), 1.0);
  torch::Tensor q = wf.div(scale.unsqueeze(1)).round_().clamp_(-127, 127).to(torch::kInt8);
  return {q, scale};
}

}  // namespace mg
