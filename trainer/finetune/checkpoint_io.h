#pragma once
// The files of one fine-tuning checkpoint (DESIGN.md section 3); the CheckpointStore
// adds MANIFEST.json, the atomic rename and LATEST.
//   adapter.safetensors     every LoRA tensor by its PEFT name, F32, metadata step
//   optimizer.safetensors   exp_avg.<name>, exp_avg_sq.<name> (F32, the tensor's shape),
//                           metadata adam_steps
//   trainer_state.json      TrainerState
// No torch: the tensors are slices of the flat fp32 buffers (flat_lora.h).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "trainer/finetune/adamw.h"
#include "trainer/finetune/trainer_state.h"

namespace mg {

struct FlatParam {
  std::string name;
  std::vector<int64_t> shape;
  size_t offset = 0, numel = 0;   // slice of the flat buffers
};

// Writes the three files into `dir` (which exists). `params` has the layout's size.
void write_checkpoint_files(const std::string& dir, const std::vector<FlatParam>& layout,
                            const float* params, const AdamW& optimizer,
                            const TrainerState& state);

struct CheckpointContents {
  TrainerState state;
  int64_t adam_steps = 0;
  std::vector<float> params, exp_avg, exp_avg_sq;   // flat, the layout's size
};

// Reads a checkpoint written by write_checkpoint_files for `layout`. Strict: every
// tensor must be present with its shape and dtype and nothing else may be there, else
// mg::Error (BadInput) naming the file and tensor.
CheckpointContents read_checkpoint_files(const std::string& dir, const std::vector<FlatParam>& layout);

}  // namespace mg
