#pragma once
// `motiongpt lm`: run a converted checkpoint on a prompt, dump every position's logits
// and print a greedy continuation. Torch-free interface so the CLI's TU stays light.
// Text is tokenized by the caller (pipeline/stages/lm_command.cpp): this library does
// not link SentencePiece, whose bundled protobuf 3.14 cannot share a process image
// with libtorch's protobuf 3.21 (docs/architecture.md#sentencepiece-behind-a-shim).
#include <cstdint>
#include <string>
#include <vector>

#include "trainer/llama/model_options.h"

namespace mg {

struct LmCheckRequest {
  ModelOptions model;              // model.dir is the HF folder
  std::string adapter_dir;         // PEFT adapter folder; empty = base model only
  std::vector<int64_t> ids;        // prompt token ids, used as given
  std::string out_npy;             // logits (T, V) float32 written here
  int64_t greedy_tokens = 0;       // continuation length (stops after EOS)
  std::string device = "cpu";
};

struct LmCheckResult {
  std::vector<int64_t> prompt_ids;
  std::vector<int64_t> continuation;  // greedy ids (EOS included when reached)
  int64_t vocab_size = 0;
};

// Throws mg::Error (BadInput) on a bad folder, adapter or ids.
LmCheckResult run_lm_check(const LmCheckRequest& request);

}  // namespace mg
