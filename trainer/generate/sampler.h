#pragma once
// Next-token sampling: temperature, top-k (keep logits >= the k-th largest, ties kept,
// as the reference), top-p (smallest set of tokens whose probability reaches p), then
// one multinomial draw from a per-row generator. temperature 0 = greedy.
#include <torch/torch.h>

#include <vector>

namespace mg {

struct SamplingOptions {
  double temperature = 0.8;
  int64_t top_k = 200;   // 0 = off
  double top_p = 1.0;    // 1 = off
};

// logits (B, V) float32; `allowed` (B, V) bool or undefined (all allowed). Rows of
// `generators` draw independently, so a row's result does not depend on the batch.
// `temperatures` (B values, or empty): row i's temperature instead of opt.temperature.
torch::Tensor sample_next(const torch::Tensor& logits, const torch::Tensor& allowed,
                          const SamplingOptions& opt, std::vector<at::Generator>& generators,
                          const std::vector<double>& temperatures = {});

// The filtered distribution of one row (exposed for tests): probabilities (V).
torch::Tensor filtered_probabilities(const torch::Tensor& logits_row, const SamplingOptions& opt);

}  // namespace mg
