#pragma once
// `lora:` — LoRA adapters. Defaults are the paper's: r 64, alpha 16, dropout
// 0.05 on q_proj and v_proj (docs/method.md#lora). Scaling = alpha / rank, as PEFT and lit-llama.
#include <cstdint>
#include <string>
#include <vector>

namespace mg {

struct LoraOptions {
  int64_t rank = 64;
  double alpha = 16.0;
  double dropout = 0.05;
  // Any of q_proj, k_proj, v_proj, o_proj, gate_proj, up_proj, down_proj.
  std::vector<std::string> targets = {"q_proj", "v_proj"};
  // Seed of the Kaiming-uniform init of every lora_A (B starts at zero).
  int64_t init_seed = 1337;
  // A PEFT adapter folder to start from instead of the fresh init; empty = none.
  std::string init_adapter;
};

}  // namespace mg
