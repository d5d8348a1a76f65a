#pragma once
// LLaMA (Hugging Face layout and math) with optional LoRA adapters, in libtorch.
// Shapes: B batch, T tokens, H hidden, V vocab, nH/nKV heads, hd head_dim, I intermediate.
// Right padding: `lengths` (B) gives each row's real length; no attention to pads.
// The model itself is in llama_model.h; PEFT export/import in peft_adapter.h.
#include <torch/torch.h>

#include <memory>
#include <string>
#include <vector>

#include "trainer/llama/lora_options.h"
#include "trainer/llama/model_options.h"

namespace mg {

struct LlamaConfig {            // from config.json
  int64_t hidden_size = 0, intermediate_size = 0, num_hidden_layers = 0;
  int64_t num_attention_heads = 0, num_key_value_heads = 0, head_dim = 0;
  int64_t vocab_size = 0, max_position_embeddings = 2048;
  double rms_norm_eps = 1e-6, rope_theta = 10000.0;
  bool tie_word_embeddings = false;
  int64_t bos_token_id = 1, eos_token_id = 2;
  std::string torch_dtype = "float32";
};

// Parses and validates <dir>/config.json; mg::Error naming the key on problems.
// num_key_value_heads defaults to num_attention_heads, head_dim to H / nH, rope_theta
// is also read from rope_parameters.rope_theta; rope_scaling other than null is
// rejected (not implemented), hidden_act must be "silu", attention_bias false.
LlamaConfig read_llama_config(const std::string& dir);
// Validates a config built in code (the checks read_llama_config applies); `source`
// names it in errors.
void validate_llama_config(const LlamaConfig& c, const std::string& source);
// The HF config.json text for `c` (architectures, model_type and every field above).
std::string llama_config_json(const LlamaConfig& c);

// Trainable LoRA parameters implied by a config, without building anything:
// sum over layers and targets of r * (in + out). LLaMA-13B, r 64, q+v: 52,428,800.
int64_t lora_parameter_count(const LlamaConfig& c, const LoraOptions& lora);
// Base parameters (embeddings, every projection, norms, lm_head unless tied).
int64_t base_parameter_count(const LlamaConfig& c);

// Per-layer incremental KV cache for batched generation. Row b holds lengths[b] valid
// positions; positions beyond it are scratch that later appends overwrite.
struct KvCache {
  std::vector<torch::Tensor> k, v;   // per layer (B, nKV, Tmax, hd), compute dtype
  torch::Tensor lengths;             // (B) int64 tokens already cached per row (on CPU)
  int64_t capacity() const { return k.empty() ? 0 : k[0].size(2); }
};

class LlamaModel;  // defined in llama_model.h (torch::nn::Module)

// What finetune/generate use. Implementation: trainer/llama/.
struct LoadedLlama {
  std::shared_ptr<LlamaModel> model;
  LlamaConfig config;
};

}  // namespace mg
