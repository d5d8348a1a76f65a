#include "trainer/training/adamw.h"

#include <cmath>

#include "core/error.h"
#include "trainer/training/tensor_file.h"

namespace mg {

AdamW::AdamW(std::vector<std::pair<std::string, torch::Tensor>> params, AdamWOptions options)
    : o_(options), params_(std::move(params)) {
  for (const auto& [name, p] : params_) {
    if (p.scalar_type() != torch::kFloat32)
      throw internal_error("AdamW: parameter " + name + " is not fp32");
    exp_avg_.push_back(torch::zeros_like(p));
    exp_avg_sq_.push_back(torch::zeros_like(p));
  }
}

void AdamW::step(double lr) {
  torch::NoGradGuard no_grad;
  ++t_;
  const double bc1 = 1.0 - std::pow(o_.beta1, double(t_));
  const double bc2 = 1.0 - std::pow(o_.beta2, double(t_));
  for (size_t i = 0; i < params_.size(); ++i) {
    torch::Tensor& p = params_[i].second;
    const torch::Tensor& g = p.grad();
    if (!g.defined()) continue;
    p.mul_(1.0 - lr * o_.weight_decay);
    exp_avg_[i].mul_(o_.beta1).add_(g, 1.0 - o_.beta1);
    exp_avg_sq_[i].mul_(o_.beta2).addcmul_(g, g, 1.0 - o_.beta2);
    torch::Tensor denom = (exp_avg_sq_[i].sqrt() / std::sqrt(bc2)).add_(o_.eps);
    p.addcdiv_(exp_avg_[i], denom, -lr / bc1);
  }
}

void AdamW::zero_grad() {
  for (auto& [name, p] : params_)
    if (p.grad().defined()) p.mutable_grad().zero_();
}

void AdamW::save(const std::string& path) const {
  std::vector<std::pair<std::string, torch::Tensor>> moments;
  for (size_t i = 0; i < params_.size(); ++i) {
    moments.emplace_back("exp_avg." + params_[i].first, exp_avg_[i]);
    moments.emplace_back("exp_avg_sq." + params_[i].first, exp_avg_sq_[i]);
  }
  save_tensors(path, moments, {{"adam_steps", std::to_string(t_)}});
}

void AdamW::load(const std::string& path) {
  std::vector<std::pair<std::string, torch::Tensor>> moments;
  for (size_t i = 0; i < params_.size(); ++i) {
    moments.emplace_back("exp_avg." + params_[i].first, exp_avg_[i]);
    moments.emplace_back("exp_avg_sq." + params_[i].first, exp_avg_sq_[i]);
  }
  const auto metadata = load_tensors(path, moments);
  t_ = metadata_int(metadata, "adam_steps", path);
  if (t_ < 0) throw bad_input("negative adam_steps").file(path).field("adam_steps");
}

}  // namespace mg
