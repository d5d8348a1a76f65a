#pragma once
// The fine-tuning recipe (`motiongpt finetune`, docs/architecture.md#distributed-training):
// LoRA on a frozen LLaMA over instructions.h5, data-parallel over the ranks of a
// Communicator. Its building blocks (AdamW, schedule, trainer state, resume policy,
// metrics.csv, flat gradients, stop signal) are trainer/training's.
//   setup    check every input on every rank before any compute (bad input: exit 2 on
//            all ranks), load the base model + LoRA, pick the checkpoint to resume
//   loop     per step: reseed dropout, forward/backward over this rank's micro-batches,
//            ONE allreduce of [LoRA grads | loss tokens | loss sum | real tokens | stop],
//            divide by the global loss-token count, clip, AdamW, log, validate, save
//   save     checkpoints every N steps, at the end, and after SIGTERM/SIGINT; then the
//            final adapter in PEFT layout
// Checkpoint files: adapter.safetensors (LoRA tensors by PEFT name, metadata step),
// optimizer.safetensors (AdamW moments), trainer_state.json (docs/formats.md#checkpoints).
// Run directory (job.output_dir): config.yaml, metrics.csv, checkpoints/, adapter/.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "trainer/distributed/communicator.h"
#include "trainer/finetune/finetune_options.h"
#include "trainer/llama/lora_options.h"
#include "trainer/llama/model_options.h"

namespace mg {

class LlamaModel;

// Validation by generation: called on rank 0 with the model being trained (eval mode,
// no grad), returns metrics.csv values by column (val_reproduced, val_gap_closed,
// val_r_precision_top3; those are broadcast to every rank). The stage builds it from the
// evaluation's parts.
using GenerationCheck = std::function<std::map<std::string, double>(std::shared_ptr<LlamaModel>)>;

struct FinetuneJob {
  ModelOptions model;
  LoraOptions lora;
  FinetuneOptions options;
  std::string model_dir;          // resolved HF folder of the base model
  std::string tokenizer_path;     // resolved tokenizer.model of the base model
  std::string instructions_path;  // resolved instructions.h5
  std::string output_dir;         // resolved run directory
  std::string device = "cpu";     // cpu | cuda (rank r uses its node-local GPU)
  int threads = 0;                // intra-op threads per rank; 0 = cores / ranks per node
  int64_t seed = 0;
  bool clean_run_keys = false;    // the key answers are keys_then_motion (AnswerTraining)
  std::string config_yaml;        // the resolved config, saved as config.yaml
  // The settings that decide the result, one "key: value" line each: a resume refuses a
  // checkpoint whose fingerprint differs (unless options.allow_resume_mismatch). The
  // recipe adds the world size.
  std::string fingerprint;
  GenerationCheck check;          // run every options.eval_every steps (empty = none)
};

struct FinetuneResult {
  int64_t steps_done = 0;          // optimizer steps completed (including resumed ones)
  std::map<std::string, double> last;  // the last logged metrics (loss, val_loss)
  bool stopped_by_signal = false;  // ended early after SIGTERM/SIGINT, checkpoint saved
  std::string last_checkpoint;     // directory of the newest checkpoint
  std::string adapter_dir;         // PEFT export (only when the run completed)
  std::string best_adapter_dir;    // the best by options.best_metric ("" = none yet)
};

// Runs the recipe on this rank. Collective: every rank of `comm` calls it. Bad input
// throws mg::Error on every rank before compute; a failure during training on one rank
// of several aborts the job (MPI_Abort) so no rank waits forever.
FinetuneResult run_finetune(const FinetuneJob& job, Communicator& comm);

// The path of the run's checkpoint store: <output_dir>/checkpoints.
std::string checkpoints_dir(const std::string& output_dir);

}  // namespace mg
