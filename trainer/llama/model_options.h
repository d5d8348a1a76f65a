#pragma once
// `model:` — the base LLaMA and its tokenizer (docs/method.md#llama). The device comes from
// `run.device` and is passed to load_llama() separately.
#include <string>
#include <vector>

namespace mg {

struct ModelOptions {
  // Hugging Face model folder: config.json + model.safetensors (or shards listed by
  // model.safetensors.index.json), and usually tokenizer.model.
  std::string dir = "models/llama";
  // SentencePiece model; empty = <dir>/tokenizer.model.
  std::string tokenizer;
  // How the frozen base weights are held: "auto" keeps the checkpoint's dtype (on CPU
  // the tensors then alias the memory-mapped file: no copy), or float32 | bfloat16; int8:
  // the layers' projections as int8 codes with per-row scales, dequantized per product
  // (embedding, head and norms keep the checkpoint's dtype; docs/method.md#memory-modes).
  std::string weights_dtype = "auto";
  // Activations / matmul dtype: "auto" = the weights' dtype (bf16 weights on a CPU
  // without bf16 arithmetic: float32; float16 on CPU: float32), or float32 | bfloat16
  // (float64 is accepted for numerical tests on CPU). LoRA A/B are float32 regardless
  // (float64 when computing in float64).
  std::string compute_dtype = "auto";
  // Longest sequence (prompt + answer) the model is asked to handle; 0 = the
  // checkpoint's max_position_embeddings.
  int64_t max_seq_len = 0;
};

}  // namespace mg
