#pragma once
// Helpers shared by the LLaMA tests: tiny configs, padded batches, error measures.
#include <torch/torch.h>

#include <string>
#include <vector>

#include "tests/common/test_env.h"
#include "trainer/llama/llama_model.h"

namespace mg::test {

// A small LLaMA; gqa: 6 query heads over 2 KV heads, else MHA with 4 heads.
inline LlamaConfig tiny_config(bool gqa, bool tied) {
  LlamaConfig c;
  c.hidden_size = gqa ? 48 : 32;
  c.num_attention_heads = gqa ? 6 : 4;
  c.num_key_value_heads = gqa ? 2 : 4;
  c.head_dim = c.hidden_size / c.num_attention_heads;
  c.intermediate_size = gqa ? 80 : 72;
  c.num_hidden_layers = 2;
  c.vocab_size = 97;
  c.max_position_embeddings = 64;
  c.rms_norm_eps = 1e-5;
  c.tie_word_embeddings = tied;
  return c;
}

inline ModelOptions fp_options(const std::string& compute = "float32") {
  ModelOptions m;
  m.compute_dtype = compute;
  return m;
}

// Right-padded (B, Tmax) int64 batch (pads = 0) and its lengths (B).
inline std::pair<torch::Tensor, torch::Tensor> pad_batch(const std::vector<std::vector<int64_t>>& rows) {
  int64_t T = 0;
  for (const auto& r : rows) T = std::max<int64_t>(T, int64_t(r.size()));
  torch::Tensor tokens = torch::zeros({int64_t(rows.size()), T}, torch::kInt64);
  torch::Tensor lengths = torch::empty({int64_t(rows.size())}, torch::kInt64);
  for (size_t b = 0; b < rows.size(); ++b) {
    for (size_t i = 0; i < rows[b].size(); ++i) tokens[b][i] = rows[b][i];
    lengths[b] = int64_t(rows[b].size());
  }
  return {tokens, lengths};
}

// Deterministic token rows of the given lengths.
inline std::vector<std::vector<int64_t>> token_rows(const std::vector<int64_t>& lengths, int64_t vocab, int seed) {
  std::vector<std::vector<int64_t>> rows;
  uint64_t s = 88172645463325252ULL + uint64_t(seed);
  for (int64_t len : lengths) {
    std::vector<int64_t> r;
    for (int64_t i = 0; i < len; ++i) {
      s ^= s << 13, s ^= s >> 7, s ^= s << 17;
      r.push_back(int64_t(s % uint64_t(vocab)));
    }
    rows.push_back(r);
  }
  return rows;
}

// max |a - b| / max |b|
inline double rel_err(const torch::Tensor& a, const torch::Tensor& b) {
  return (a.to(torch::kFloat64) - b.to(torch::kFloat64)).abs().max().item<double>() /
         b.to(torch::kFloat64).abs().max().item<double>();
}

// Fills every LoRA B with N(0, 0.05^2) so the adapters change the output.
inline void randomize_lora_b(LlamaModel& m, int seed) {
  torch::NoGradGuard g;
  torch::manual_seed(seed);
  for (auto& [name, p] : m.lora_parameters())
    if (name.find("lora_B") != std::string::npos) p.normal_(0.0, 0.05);
}

inline std::string oracle_script() { return source_dir() + "/tests/trainer_llama/hf_llama_oracle.py"; }

}  // namespace mg::test
