#pragma once
// `base_lm:` — a small LLaMA made by the pipeline when no pretrained weights are at hand
// (the demo). No weights ship with the project and none are downloaded, so the demo
// builds a random LLaMA in the Hugging Face layout around the tokenizer `instruct`
// trained, and LoRA learns the task on top of it. With real weights leave create off.
#include <cstdint>
#include <string>

namespace mg {

struct BaseLmOptions {
  bool create = false;          // write a random base model into model.dir
  std::string tokenizer;        // SentencePiece model copied next to it; empty = instruct.tokenizer
  int64_t hidden_size = 128;
  int64_t intermediate_size = 352;
  int64_t layers = 4;
  int64_t heads = 4;
  int64_t kv_heads = 2;         // grouped-query attention, as newer LLaMAs
  int64_t max_positions = 1024;
  int64_t seed = 0;             // 0 = run.seed
};

}  // namespace mg
