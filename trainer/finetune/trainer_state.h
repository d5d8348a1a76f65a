#pragma once
// trainer_state.json of a checkpoint: the counters and the identity of the run, so that
// a resumed run continues exactly where the saved one stood. The data position is a pure
// function of `step` (sampler.h) and dropout is reseeded from (seed, rank, step) before
// every step, so no sampler or RNG stream needs saving beyond these numbers.
//   {"format": "motiongpt.finetune_state", "version": 1, "step": 100, "world_size": 2,
//    "global_batch": 256, "micro_batch": 4, "seed": 1234, "epoch": 1,
//    "config_sha256": "...", "config": "<fingerprint text>", "elapsed_s": 812.5,
//    "tokens_seen": 7340032, "rng": "...", "motiongpt_version": "motiongpt 0.1.0 (...)"}
#include <cstdint>
#include <string>

namespace mg {

struct TrainerState {
  int64_t step = 0;            // optimizer steps completed
  int world_size = 1;
  int global_batch = 0, micro_batch = 0;
  int64_t seed = 0;
  int64_t epoch = 0;           // epoch of the next step (informational)
  std::string config_sha256;   // sha256 of `config`
  std::string config;          // the settings that decide the result (see FinetuneJob)
  double elapsed_s = 0.0;      // training wall time so far, over all sessions
  int64_t tokens_seen = 0;     // real (unpadded) tokens trained on, all ranks

  std::string to_json() const;
  // Throws mg::Error (BadInput) naming `source` and the key on a malformed file.
  static TrainerState from_json(const std::string& text, const std::string& source);
};

// The dropout seed of `rank` at `step`: torch is reseeded with it before every step.
uint64_t step_seed(int64_t seed, int rank, int64_t step);

// The first line where two fingerprint texts differ ("lr: 0.003 vs lr: 0.001"), or "".
std::string first_difference(const std::string& saved, const std::string& current);

}  // namespace mg
