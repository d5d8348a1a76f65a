#pragma once
// AdamW (Loshchilov & Hutter; the update of torch.optim.AdamW without amsgrad) over named
// fp32 parameter tensors on any device; the moments live beside them:
//   p <- p * (1 - lr * wd)
//   m <- b1 m + (1 - b1) g            v <- b2 v + (1 - b2) g^2
//   p <- p - lr / (1 - b1^t) * m / (sqrt(v) / sqrt(1 - b2^t) + eps)
// t counts the updates this optimizer has made (restored on resume). Weight decay
// applies to every parameter given (the reference's choice for LoRA and the VQ-VAE).
#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace mg {

struct AdamWOptions {
  double beta1 = 0.9, beta2 = 0.999, eps = 1e-8, weight_decay = 0.01;
};

class AdamW {
 public:
  // `params` must be fp32 leaf tensors; their names key the saved moments.
  AdamW(std::vector<std::pair<std::string, torch::Tensor>> params, AdamWOptions options);

  // One update with each parameter's .grad(); a parameter without a gradient is left
  // untouched (no decay, no moment update), as torch does.
  void step(double lr);
  // Zeroes every gradient in place (keeps the tensors: no reallocation per step).
  void zero_grad();

  int64_t steps_taken() const { return t_; }
  // Whether step() updates contiguous float32 CPU tensors in one pass (fused_adamw.h):
  // only where that gives the torch ops' bits, checked once per process.
  static bool fused_on_this_cpu();
  const std::vector<std::pair<std::string, torch::Tensor>>& params() const { return params_; }

  // optimizer.safetensors: "exp_avg.<name>" and "exp_avg_sq.<name>" (F32, the parameter's
  // shape) for every parameter, metadata adam_steps (docs/formats.md#checkpoints).
  void save(const std::string& path) const;
  // Strict: every moment present with its shape and nothing else, else mg::Error
  // (BadInput) naming the file and tensor.
  void load(const std::string& path);

 private:
  AdamWOptions o_;
  std::vector<std::pair<std::string, torch::Tensor>> params_;
  std::vector<torch::Tensor> exp_avg_, exp_avg_sq_;  // same shapes as params_
  int64_t t_ = 0;
};

}  // namespace mg
