#pragma once
// Setup of the fine-tuning recipe: every check that can fail on user input runs here,
// on every rank, before any compute (cheap ones first: batch arithmetic, files present,
// tokenizer identity, splits non-empty; then the model load).
#include <functional>
#include <optional>
#include <string>

#include "dataprep/h5/instructions_file.h"
#include "trainer/distributed/communicator.h"
#include "trainer/finetune/finetune.h"
#include "trainer/finetune/trainer_state.h"
#include "trainer/llama/llama.h"

namespace mg {

struct FinetuneInputs {
  InstructionsFile data;   // train (and val) splits
  LoadedLlama llama;       // base model with fresh (or init_adapter) LoRA
  int accumulation = 1;    // micro-batches per rank per optimizer step
};

// Throws mg::Error (BadInput) naming the file and field on any problem.
FinetuneInputs load_finetune_inputs(const FinetuneJob& job, int world_size);

// Runs `fn` on every rank and agrees on the outcome: when any rank threw, every rank
// throws (its own error, or one saying which exit code another rank reported), so no
// rank proceeds into a collective the others will never join.
void run_agreed(Communicator& comm, const std::function<void()>& fn);

// The checkpoint to resume from per options.resume (auto | never | DIR), decided on
// rank 0 and broadcast; nullopt = start fresh.
std::optional<std::string> choose_resume_checkpoint(const FinetuneJob& job, Communicator& comm);

// Refuses (mg::Error BadInput) a checkpoint made with another world size, global or
// micro batch, seed or fingerprint, unless options.allow_resume_mismatch (then warns).
void check_resume_compatible(const TrainerState& saved, const FinetuneJob& job, int world_size,
                             const std::string& dir);

}  // namespace mg
