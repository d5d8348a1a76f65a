#pragma once
// trainer_state.json of a checkpoint, the same for every recipe: the counters and the
// identity of the run, so that a resumed run continues exactly where the saved one
// stood (docs/formats.md#trainer_statejson):
//   {"format": "motiongpt.trainer_state", "version": 1, "recipe": "finetune",
//    "step": 100, "world_size": 2, "epoch": 1, "elapsed_s": 812.5, "items_seen": 7340032,
//    "fingerprint": "<one 'key: value' line per setting that decides the result>",
//    "fingerprint_sha256": "...", "last": {"loss": 0.91, ...}}
// The data position of every recipe is a pure function of `step`, and random streams are
// reseeded from (seed, rank, step) (step_seed), so no sampler or RNG state is saved.
#include <cstdint>
#include <map>
#include <string>

namespace mg {

struct TrainerState {
  std::string recipe;            // "vqvae-train" | "finetune" | "evaluator-train"
  int64_t step = 0;              // optimizer steps completed
  int world_size = 1;
  int64_t epoch = 0;             // epoch of the next step (informational)
  double elapsed_s = 0.0;        // training wall time so far, over all sessions
  int64_t items_seen = 0;        // what the recipe counts (tokens, windows, pairs), all ranks
  std::string fingerprint;       // the settings that decide the result (see below)
  std::map<std::string, double> last;  // the last logged metrics, reported by a run
                                       // resumed at its end

  std::string to_json() const;
  // Throws mg::Error (BadInput) naming `source` and the key on a malformed file.
  static TrainerState from_json(const std::string& text, const std::string& source);
};

// The first line where two fingerprint texts differ, as "checkpoint has 'X', this run
// has 'Y'", or "" when they are equal.
std::string first_difference(const std::string& saved, const std::string& current);

// Refuses (mg::Error BadInput naming `dir` and `field`, with the first differing
// setting) a checkpoint of another recipe or fingerprint; with allow_mismatch it warns
// instead.
void check_resumable(const TrainerState& saved, const std::string& recipe,
                     const std::string& fingerprint, bool allow_mismatch, const std::string& dir,
                     const std::string& field);

// The seed torch is reseeded with before `step` on `rank` (dropout, quantizer noise):
// resuming replays the same streams.
uint64_t step_seed(int64_t seed, int rank, int64_t step);

}  // namespace mg
