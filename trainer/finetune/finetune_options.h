#pragma once
// `finetune:` — data-parallel LoRA fine-tuning. Defaults are the paper's
// (docs/method.md#fine-tuning): lr 3e-3, 100 warm-up steps then constant, global
// batch 256 = micro-batch 4 x accumulation, AdamW with weight decay 0.01. The LoRA
// hyper-parameters (r 64, alpha 16, dropout 0.05) live in the `lora:` section.
#include <cstdint>
#include <string>
#include <vector>

namespace mg {

struct FinetuneOptions {
  // Inputs and outputs (relative paths are under run.work_dir).
  std::string instructions = "instructions.h5";  // written by `instruct`
  std::string output = "finetune";               // run dir: metrics.csv, checkpoints/, adapter/
  std::string train_split = "train";
  std::string val_split = "val";

  // Launch: `pipeline run` (or a plain `motiongpt finetune`) with ranks > 1 re-executes
  // itself under `<mpirun> -np ranks`; under an MPI launcher the world size is the
  // launcher's and this field is ignored.
  int ranks = 1;
  std::string mpirun = "mpirun";

  // Data.
  int64_t steps = 585;             // optimizer steps (reference: 585 x 256 = 150k samples)
  int global_batch = 256;          // examples per optimizer step, over all ranks
  int micro_batch = 4;             // examples per forward/backward on one rank
  int max_seq_len = 512;           // longer sequences are truncated (reference block_size)
  bool group_by_length = false;    // sort each step's examples by length: less padding
  // Keep each decoder layer's input only and recompute its activations in the backward
  // (exact: the same loss and gradients; docs/method.md#memory-modes). Less memory, one
  // more forward's time.
  bool activation_checkpointing = false;
  std::string loss_on = "response";  // response (paper Eq. 4: answer + EOS) | all (reference code)
  // Share of the answer's code tokens that the model's input shows as a random code token
  // (T2M-GPT's 1 - pkeep; the targets stay true, docs/method.md#answer-noise): a
  // teacher-forced prefix is then not always right, so the text and the pose condition
  // weigh more. 0 = off (the reference).
  double answer_noise = 0.0;
  // Each target of a key answer's key list (keys_first, keys_then_motion; its ';'
  // included) counts this many times in the loss (docs/method.md#key-list-weight).
  // 1 = plain.
  int64_t key_list_weight = 1;

  // Optimizer and schedule.
  double lr = 3e-3;
  double min_lr = 0.0;             // floor of the cosine schedule
  std::string schedule = "constant";  // constant | cosine (after warm-up)
  int64_t warmup_steps = 100;      // lr = lr * (step + 1) / warmup for the first steps
  double weight_decay = 0.01;
  double beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  double grad_clip = 1.0;          // max global L2 norm of the gradient; 0 = off

  // Validation, logging, checkpoints.
  int64_t val_every = 100;         // steps between validations; 0 = never
  int64_t val_examples = 400;      // first N examples of the val split (0 = all)
  // Validation by generation (rank 0): every eval_every steps the model answers the
  // evaluate.tasks prompts of the first eval_items val motions; the share of answers that
  // reproduce their condition, the gap to the VQ floor they close and (with
  // evaluate.evaluator) the text-only R-Precision go to metrics.csv. 0 = never.
  int64_t eval_every = 0;
  int64_t eval_items = 64;
  // The adapter with the best value of this metrics.csv column is kept in
  // <output>/best_adapter/ beside the last: val_loss (lower is better), val_reproduced,
  // val_gap_closed or val_r_precision_top3 (higher is better; need eval_every).
  std::string best_metric = "val_loss";
  int64_t log_every = 10;          // steps between progress lines
  int64_t checkpoint_every = 100;  // steps between checkpoints (one is always written at the end)
  int keep_last = 3;               // checkpoints kept
  std::string resume = "auto";     // auto (newest valid checkpoint, if any) | never | <dir>
  bool allow_resume_mismatch = false;  // resume even if world size / config differ
};

}  // namespace mg
