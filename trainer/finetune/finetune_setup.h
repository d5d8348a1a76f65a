#pragma once
// Setup of the fine-tuning recipe: every check that can fail on user input runs here,
// on every rank, before any compute (cheap ones first: batch arithmetic, files present,
// tokenizer identity, splits non-empty; then the model load).
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/h5/instructions_file.h"
#include "trainer/distributed/communicator.h"
#include "trainer/finetune/finetune.h"
#include "trainer/finetune/micro_batch.h"
#include "trainer/llama/llama.h"

namespace mg {

struct FinetuneInputs {
  InstructionsFile data;   // train (and val) splits
  LoadedLlama llama;       // base model with fresh (or init_adapter) LoRA
  AnswerTraining answers;  // answer_training() when answer_noise or key_list_weight asks for it
  int accumulation = 1;    // micro-batches per rank per optimizer step
};

// Throws mg::Error (BadInput) naming the file and field on any problem.
FinetuneInputs load_finetune_inputs(const FinetuneJob& job, int world_size);

}  // namespace mg
