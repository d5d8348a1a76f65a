#include "trainer/training/adamw.h"

#include <cmath>

#include "core/error.h"
#include "trainer/training/fused_adamw.h"
#include "trainer/training/tensor_file.h"

namespace mg {
namespace {

// One tensor's update through torch's ops: the reference, and the path wherever the
// fused loop would not give the same bits (another device, dtype, layout or CPU).
void torch_ops_update(torch::Tensor& p, const torch::Tensor& g, torch::Tensor& m, torch::Tensor& v,
                      const AdamWOptions& o, double lr, double bc1, double bc2) {
  p.mul_(1.0 - lr * o.weight_decay);
  m.mul_(o.beta1).add_(g, 1.0 - o.beta1);
  v.mul_(o.beta2).addcmul_(g, g, 1.0 - o.beta2);
  torch::Tensor denom = (v.sqrt() / std::sqrt(bc2)).add_(o.eps);
  p.addcdiv_(m, denom, -lr / bc1);
}

AdamWConstants constants(const AdamWOptions& o, double lr, double bc1, double bc2) {
  return {float(1.0 - lr * o.weight_decay), float(o.beta1), float(1.0 - o.beta1), float(o.beta2),
          float(1.0 - o.beta2), float(std::sqrt(bc2)), float(o.eps), float(-lr / bc1)};
}

bool fusable(const torch::Tensor& t) {
  return t.device().is_cpu() && t.scalar_type() == torch::kFloat32 && t.is_contiguous();
}

void fused_update(torch::Tensor& p, const torch::Tensor& g, torch::Tensor& m, torch::Tensor& v,
                  const AdamWOptions& o, double lr, double bc1, double bc2) {
  fused_adamw(p.data_ptr<float>(), g.data_ptr<float>(), m.data_ptr<float>(), v.data_ptr<float>(), p.numel(),
              constants(o, lr, bc1, bc2));
}

}  // namespace

bool AdamW::fused_on_this_cpu() {
  static const bool same = [] {
    torch::NoGradGuard no_grad;
    // Past two parallel chunks, with a tail of every vector width. Values from formulas,
    // not from the global generator: a run's draws must not depend on this check.
    const auto i = torch::arange(70001, torch::kFloat32);
    const torch::Tensor p = torch::sin(i * 0.37), g = torch::cos(i * 0.11) * 0.01;
    const torch::Tensor m = torch::sin(i * 0.05) * 1e-3, v = (torch::cos(i * 0.23) + 1.1) * 1e-5;
    const AdamWOptions o{0.9, 0.999, 1e-8, 0.01};
    const double lr = 3e-3, bc1 = 1.0 - std::pow(o.beta1, 7.0), bc2 = 1.0 - std::pow(o.beta2, 7.0);
    torch::Tensor p1 = p.clone(), m1 = m.clone(), v1 = v.clone(), p2 = p.clone(), m2 = m.clone(), v2 = v.clone();
    torch_ops_update(p1, g, m1, v1, o, lr, bc1, bc2);
    fused_update(p2, g, m2, v2, o, lr, bc1, bc2);
    return torch::equal(p1, p2) && torch::equal(m1, m2) && torch::equal(v1, v2);
  }();
  return same;
}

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
    if (fusable(p) && fusable(g) && fusable(exp_avg_[i]) && fusable(exp_avg_sq_[i]) && fused_on_this_cpu())
      fused_update(p, g, exp_avg_[i], exp_avg_sq_[i], o_, lr, bc1, bc2);
    else
      torch_ops_update(p, g, exp_avg_[i], exp_avg_sq_[i], o_, lr, bc1, bc2);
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
