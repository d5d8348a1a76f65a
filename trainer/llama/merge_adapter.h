#pragma once
// `motiongpt merge`: a base LLaMA + a PEFT LoRA adapter -> one Hugging Face model folder
// with the adapter merged into the weights (W + alpha/r * B A), which any LLaMA loader
// reads without PEFT.
#include <cstdint>
#include <string>

#include "trainer/llama/model_options.h"

namespace mg {

struct MergeJob {
  ModelOptions model;        // model.dir: the base folder; model.tokenizer: "" = <dir>/tokenizer.model
  std::string adapter_dir;   // adapter_config.json + adapter_model.safetensors
  std::string output_dir;    // must not exist yet
  std::string device = "cpu";
};

struct MergeResult {
  int64_t tensors = 0;
  int64_t files = 0;         // safetensors files written (the base's shard count)
  std::string dtype;         // "BF16", ...
};

// The merged folder follows the base: the same dtype, and the same shard files (with
// model.safetensors.index.json) when the base is sharded. It gets config.json,
// tokenizer.model and the base's tokenizer / generation JSON files, and the weights
// record build_version() as safetensors metadata `motiongpt_version`. It is written as
// <output_dir>.partial/ and renamed when complete. mg::Error (BadInput) naming the path
// when the output exists, the adapter or tokenizer is missing, or the adapter does not
// fit the base.
MergeResult merge_adapter(const MergeJob& job);

}  // namespace mg
