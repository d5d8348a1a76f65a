#pragma once
// The `vqvae-train` recipe (docs/method.md#vq-vae-training): setup (motions.h5, model,
// optimizer, resume) -> loop {batch, forward, loss, backward, AdamW, log, validate,
// checkpoint} -> export. Its building blocks are trainer/training's.
//
// Run folder <dir> (= run.work_dir/vqvae by default):
//   <dir>/metrics.csv                 step, losses, lr, windows/s, validation columns
//   <dir>/checkpoints/step-000100/{model.safetensors, optimizer.safetensors,
//                                  trainer_state.json, MANIFEST.json}, LATEST
// and the final weights (reference names) at `weights_path`. SIGTERM/SIGINT end the
// run after the current step with a checkpoint (stopped_by_signal).
//
// Exact resume: the data position is a pure function of (seed, step) (window_sampler.h),
// quantizer noise is drawn from generators seeded by (seed, step), and no other random
// stream is consumed after model initialisation, so restoring weights, quantizer EMA
// state, AdamW moments and the step makes the continuation bit-identical (CPU, same
// thread count) to a run that never stopped. There is no global torch RNG state to save.
// The k3 convolutions' path (vqvae.train.conv_algorithm, "auto" resolved per CPU) is
// recorded in each checkpoint and kept on resume: the two paths round differently.
#include <cstdint>
#include <string>

#include "trainer/vqvae/vqvae_options.h"

namespace mg {

struct VqvaeTrainJob {
  std::string motions_path;     // motions.h5
  std::string dir;              // run folder (checkpoints, metrics.csv)
  std::string weights_path;     // final exported weights
  VqvaeOptions opts;
  uint64_t seed = 1234;
  std::string device = "cpu";   // cpu | cuda
  int threads = 0;              // compute threads; 0 = this node's cores shared by its ranks
  // The settings that decide the weights, one "key: value" line each (the stage's
  // result config): a resume refuses a checkpoint whose fingerprint differs.
  std::string fingerprint;
  // Stop after this step without the final export, as if the process were killed right
  // after it (0 = run to opts.train.steps). For time-boxed jobs and resume tests.
  int64_t stop_after = 0;
  std::string config_yaml;      // resolved config, stored with the outputs
};

struct VqvaeValMetrics {
  double recon = 0;        // SmoothL1 of normalized features (mean over all values)
  double mpjpe_m = 0;      // mean per-joint position error, metres (recover_from_ric)
  double usage = 0;        // share of the codebook used by the val codes
  double perplexity = 0;   // of the val code distribution
  int64_t clips = 0;
};

struct VqvaeTrainResult {
  int64_t first_step = 1;  // 1, or the resumed checkpoint's step + 1
  int64_t last_step = 0;
  double last_loss = 0;
  VqvaeValMetrics val;     // the last validation (also after a resume at the end)
  bool exported = false;
  bool stopped_by_signal = false;  // ended early after SIGTERM/SIGINT, checkpoint saved
};

// Throws mg::Error (BadInput) for a bad motions file, config or checkpoint.
VqvaeTrainResult train_vqvae(const VqvaeTrainJob& job);

}  // namespace mg
