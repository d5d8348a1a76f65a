#pragma once
// Creating the demo's base model (see base_lm_options.h).
#include <string>

#include "trainer/base_lm/base_lm_options.h"

namespace mg {

struct BaseLmReport {
  int64_t vocab_size = 0;
  int64_t parameters = 0;
};

// Writes config.json + model.safetensors (float32) + tokenizer.model (a byte copy of
// `tokenizer_path`, so instructions made with it match the model's tokenizer hash)
// into `dir`. mg::Error (BadInput) if the tokenizer is missing or not SentencePiece, or
// the sizes are inconsistent (hidden not divisible by heads, heads by kv_heads).
BaseLmReport create_base_lm(const std::string& dir, const std::string& tokenizer_path,
                            const BaseLmOptions& opts, uint64_t seed);

}  // namespace mg
