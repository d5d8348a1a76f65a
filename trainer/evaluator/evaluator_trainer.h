#pragma once
// The `evaluator-train` recipe (docs/method.md#training-an-evaluator): a text-motion
// evaluator of the T2M design for datasets without a released one, data-parallel over
// the ranks of a Communicator like finetune.
//   setup    motions.h5 (normalized with its /mean, /std), the caption pairs of the
//            train/val/test splits, the word vocabulary (GloVe, or learned), the networks
//   phase 1  steps [0, movement_steps): the movement autoencoder on random windows
//   phase 2  the text and motion encoders (movement encoder frozen) with a contrastive
//            loss over each micro-batch; validation every val_every steps keeps the best
//   export   the best evaluator with its statistics and word vectors, and report.json
//            (real-motion R-Precision top-1/2/3 and MM-Dist on val and test)
// Output folder: evaluator.safetensors, mean.npy, std.npy, word_vectors.npy, words.txt
// (the five files evaluate reads, as for an imported evaluator), best.safetensors,
// report.json, metrics.csv, config.yaml, checkpoints/step-NNNNNN/.
// Exact resume: data positions, crops, negative pairings and dropout are pure functions
// of (seed, rank, step), so restoring weights, moments and the step continues the run
// bit for bit (same world size).
#include <cstdint>
#include <string>

#include "trainer/distributed/communicator.h"
#include "trainer/evaluator/evaluator_options.h"
#include "trainer/evaluator/text_motion_evaluator.h"

namespace mg {

struct EvaluatorTrainJob {
  std::string motions_path;
  std::string output_dir;
  EvaluatorTrainOptions opts;
  int64_t seed = 1234;
  std::string device = "cpu";
  int threads = 0;                 // 0 = cores / ranks per node
  // The settings that decide the result, one "key: value" line each (the stage's result
  // config): a resume refuses a checkpoint whose fingerprint differs.
  std::string fingerprint;
  std::string config_yaml;         // the resolved config, saved as config.yaml
};

struct EvaluatorTrainResult {
  int64_t steps_done = 0;
  bool stopped_by_signal = false;  // ended early after SIGTERM/SIGINT, checkpoint saved
  int64_t best_step = 0;           // the step whose weights were exported
  RetrievalScore val, test;        // of the exported evaluator, real motions
};

// Collective: every rank of `comm` calls it. Bad input throws mg::Error on every rank
// before compute; a failure during training on one rank of several aborts the job.
EvaluatorTrainResult train_evaluator(const EvaluatorTrainJob& job, Communicator& comm);

// The five files of an evaluator folder.
EvaluatorFiles evaluator_files(const std::string& dir);

}  // namespace mg
