#pragma once
// PEFT adapter export/import (docs/formats.md#peft-adapter) and merged HF export.
//   <dir>/adapter_config.json   peft_type LORA, task_type CAUSAL_LM, r, lora_alpha, ...
//   <dir>/adapter_model.safetensors
//     base_model.model.model.layers.N.self_attn.q_proj.lora_A.weight (r, in), ...lora_B.weight (out, r)
// Tensors are written float32 (PEFT loads them in the model's dtype).
#include <map>
#include <string>

#include "checkpoints/safetensors/safetensors.h"
#include "trainer/llama/llama_model.h"

namespace mg {

// Writes both files atomically (the directory is created). `lora` supplies r, alpha,
// dropout and targets for the config; they must match the model's adapters.
void save_peft_adapter(const std::string& dir, LlamaModel& model, const LoraOptions& lora,
                       const std::string& base_model_name);

// Reads a PEFT adapter into `model`: adds LoRA branches for the adapter's targets if the
// model has none (or checks they match), copies every tensor (shape checked), sets the
// scale from lora_alpha / r. Accepts names with or without the ".default" adapter name.
// Strict accounting: an unknown or unconsumed tensor, a missing one, a different rank
// or an unsupported config (bias != none, fan_in_fan_out, rank_pattern...) is an
// mg::Error (BadInput) naming the file and key. Returns the options it read.
LoraOptions load_peft_adapter(const std::string& dir, LlamaModel& model);

// How save_merged lays out the weights.
struct MergedLayout {
  DType dtype = DType::F32;                     // F32, BF16 or F16
  std::map<std::string, std::string> shard_of;  // tensor name -> file; empty = one model.safetensors
  std::map<std::string, std::string> metadata;  // safetensors header metadata of every file
};

// Writes the merged model (W + scale*B*A for adapted projections) in the HF layout:
// config.json and the weights, as one model.safetensors or as the shards of
// layout.shard_of (which must name every tensor) + model.safetensors.index.json. Shards
// are merged and written one at a time, so memory holds one shard. Each file atomic.
void save_merged(const std::string& dir, const LlamaModel& model, const MergedLayout& layout);

}  // namespace mg
