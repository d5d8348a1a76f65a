#include "trainer/generate/sampler.h"

#include <limits>

#include "core/error.h"
#include "trainer/runtime/torch_draws.h"

namespace mg {

torch::Tensor filtered_probabilities(const torch::Tensor& logits_row, const SamplingOptions& opt) {
  auto x = logits_row.to(torch::kFloat32) / opt.temperature;
  const double neg_inf = -std::numeric_limits<double>::infinity();
  if (opt.top_k > 0 && opt.top_k < x.size(0)) {
    auto kth = std::get<0>(torch::topk(x, opt.top_k)).min();
    x = x.masked_fill(x < kth, neg_inf);
  }
  auto probs = torch::softmax(x, 0);
  if (opt.top_p < 1.0) {
    auto sorted = torch::sort(probs, /*dim=*/0, /*descending=*/true);
    auto p = std::get<0>(sorted), idx = std::get<1>(sorted);
    auto before = p.cumsum(0) - p;  // mass strictly before each token
    auto drop = before >= opt.top_p;
    drop[0] = false;                // always keep the most likely token
    probs = probs.index_fill(0, idx.masked_select(drop), 0.0);
    probs = probs / probs.sum();
  }
  return probs;
}

torch::Tensor sample_next(const torch::Tensor& logits, const torch::Tensor& allowed,
                          const SamplingOptions& opt, std::vector<at::Generator>& generators,
                          const std::vector<double>& temperatures) {
  const int64_t b = logits.size(0);
  if (int64_t(generators.size()) != b) throw internal_error("sample_next: one generator per row");
  if (!temperatures.empty() && int64_t(temperatures.size()) != b)
    throw internal_error("sample_next: one temperature per row");
  auto x = logits.to(torch::kCPU, torch::kFloat32);
  if (allowed.defined())
    x = x.masked_fill(allowed.to(torch::kCPU).logical_not(), -std::numeric_limits<float>::infinity());
  std::vector<int64_t> out(static_cast<size_t>(b));
  for (int64_t i = 0; i < b; ++i) {
    SamplingOptions row = opt;
    if (!temperatures.empty()) row.temperature = temperatures[size_t(i)];
    if (row.temperature <= 0) { out[size_t(i)] = x[i].argmax().item<int64_t>(); continue; }
    auto probs = filtered_probabilities(x[i], row);
    out[size_t(i)] = draw_categorical(probs, generators[size_t(i)]);  // torch::multinomial's draw
  }
  return torch::tensor(out, torch::kLong);
}

}  // namespace mg
