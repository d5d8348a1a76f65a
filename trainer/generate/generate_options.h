#pragma once
// `generate:` — sampling motions from the fine-tuned model (docs/method.md#generation). Defaults are the
// reference's sampler (temperature 0.8, top-k 200) with constrained decoding on.
#include <cstdint>
#include <string>
#include <vector>

namespace mg {

struct GenerateOptions {
  // Model: the base is `model.dir`; the adapter is ours (finetune output) or any PEFT
  // adapter folder. Empty = <work_dir>/finetune/adapter.
  std::string adapter;
  std::string vqvae;                 // VQ-VAE weights; empty = <work_dir>/vqvae/vqvae.safetensors
  std::string output = "generate";   // folder of samples (relative to run.work_dir)

  // Sampling.
  double temperature = 0.8;
  int64_t top_k = 200;               // 0 = off
  double top_p = 1.0;                // nucleus; 1 = off
  int64_t max_new_tokens = 200;
  int64_t max_codes = 49;            // longest answer accepted (196 frames / 4)
  int64_t max_caption_tokens = 64;   // m2t: a caption ends at EOS or after this many tokens
  // m2t: the sampling temperature of captions; 0 = greedy, the most likely caption
  // (docs/method.md#captions).
  double caption_temperature = 0.0;
  bool constrained = true;           // only tokens that keep the answer a valid code list
  // Key prompts: sample this many answers and keep the one whose motion holds its keys
  // best by the VQ-VAE's round trip (docs/method.md#key-candidates); 1 = the plain answer.
  int64_t key_candidates = 1;
  int64_t batch_size = 16;           // rows decoded at once (continuous batching)
  int64_t seed = 0;                  // 0 = run.seed
  // Launch: like finetune, ranks > 1 re-executes under `<mpirun> -np ranks`; the ranks
  // share the prompts and each sample is the one of a single process.
  int ranks = 1;
  std::string mpirun = "mpirun";

  // What the pipeline's generate stage makes: for each task, `samples_per_task` prompts
  // built from the first test-split motions (their caption; conditions from their codes;
  // m2t captions the motion itself).
  std::vector<std::string> tasks = {"t2m", "init", "last", "key"};
  int64_t samples_per_task = 1;
  std::string split = "test";

  // Outputs per sample.
  bool render = true;                // GIF animation + PNG key-frame strip
  bool bvh = true;
  int render_size = 400;
};

}  // namespace mg
