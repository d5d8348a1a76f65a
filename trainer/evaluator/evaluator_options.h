#pragma once
// `evaluator_train:` — training a text-motion evaluator (the T2M evaluator's design,
// docs/method.md#training-an-evaluator) on motions.h5, for datasets without a released
// one. Sizes default to the released HumanML3D evaluator's; the demo uses small ones.
#include <cstdint>
#include <string>

namespace mg {

struct EvaluatorTrainOptions {
  // Off by default: HumanML3D and KIT-ML runs import the released evaluator instead.
  bool enabled = false;
  // Inputs and output (relative paths are under run.work_dir).
  std::string motions;               // empty = data.output
  std::string output = "evaluator";  // evaluator.safetensors, mean.npy, std.npy, word_vectors.npy,
                                     // words.txt, report.json, metrics.csv, checkpoints/
  // Fixed word vectors (GloVe's our_vab_data.npy + a word list); empty = learn a
  // word_dim embedding of the train captions' words with the encoders.
  std::string glove_vectors, glove_words;
  int min_word_count = 1;            // rarer train words map to unk

  // Sizes (EvaluatorDims).
  int word_dim = 300, text_hidden = 512, movement_hidden = 512, movement_latent = 512;
  int motion_hidden = 1024, embedding = 512;

  // Phase 1: the movement autoencoder on random windows (L1 reconstruction plus latent
  // sparsity and smoothness, as text-to-motion's Decomp_SP001_SM001).
  int64_t movement_steps = 2000;
  int movement_batch = 64;
  int movement_window = 64;          // frames (a multiple of 4)
  double movement_lr = 1e-4;
  double sparsity = 0.001, smoothness = 0.001;

  // Phase 2: text and motion encoders (movement encoder frozen), contrastive: positive
  // pairs pulled together, each text pushed `margin` away from another micro-batch
  // motion (a shifted pairing; pairs with the same caption text are not negatives).
  int64_t steps = 20000;             // matching steps after the movement phase
  int global_batch = 32;             // pairs per step, over all ranks
  int micro_batch = 32;              // pairs per contrastive group on one rank
  double lr = 1e-4;
  double margin = 10.0;
  int min_frames = 40;               // shorter motions (or caption spans) are skipped
  int max_frames = 196;              // random crops of at most this many frames
  int max_words = 20;
  double grad_clip = 0.0;            // 0 = off

  // Validation (val split, R-Precision in pools of 32) and model selection: the exported
  // evaluator is the one with the best val top-3 R-Precision.
  int64_t val_every = 500;
  int64_t log_every = 100;
  int64_t checkpoint_every = 1000;
  int keep_last = 2;
  std::string resume = "auto";       // auto | never | <checkpoint dir>
  bool allow_resume_mismatch = false;

  // Launch: like finetune, ranks > 1 re-executes under `<mpirun> -np ranks`.
  int ranks = 1;
  std::string mpirun = "mpirun";
};

}  // namespace mg
