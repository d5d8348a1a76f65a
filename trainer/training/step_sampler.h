#pragma once
// Which examples each rank trains on at each optimizer step, for every data-parallel
// recipe (finetune, evaluator-train; docs/architecture.md#distributed-training).
// One global permutation of the train split per epoch, drawn from (seed, epoch). The
// examples are consumed as one endless stream: step s takes stream positions
// [s * global_batch, (s + 1) * global_batch), position p being example
// perm(p / N)[p % N], so a step may straddle two epochs. The step is cut into
// W x A consecutive micro-batches of micro_batch examples; rank r takes every W-th of
// them (micro-batches r, r + W, ...). A micro-batch therefore holds the same examples
// whatever W is: W ranks x A micro-steps compute exactly the per-micro-batch gradients
// of 1 rank x W*A micro-steps, and only the order of their summation differs.
// Everything is a pure function of the step: resuming needs no sampler state.
//
// With group_by_length, a step's examples are first sorted by length (longest first,
// ties by stream order), so every micro-batch holds similar lengths and pads less, and
// consecutive micro-batches (which go to different ranks) cost about the same; the
// step's set of examples, and so the summed gradient, does not change.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/random.h"

namespace mg {

struct SamplerOptions {
  uint64_t seed = 0;
  int global_batch = 256;
  int micro_batch = 4;
  int world_size = 1;
  int rank = 0;
  bool group_by_length = false;
  std::string section = "finetune";  // the config section errors name
};

class EpochSampler {
 public:
  // `lengths` (one per example of the split, tokens) is only read with group_by_length.
  // Throws mg::Error (BadInput, field <section>.global_batch) when global_batch is not a
  // multiple of micro_batch x world_size, or when the split is empty.
  EpochSampler(std::vector<int64_t> lengths, SamplerOptions options);

  int accumulation_steps() const { return accumulation_; }
  int64_t examples() const { return int64_t(lengths_.size()); }
  // The epoch that stream position `step * global_batch` falls in.
  int64_t epoch_of_step(int64_t step) const;
  // The global batch of `step` in the order ranks pick from (grouped when enabled).
  std::vector<int64_t> step_examples(int64_t step) const;
  // This rank's micro-batches at `step`: accumulation_steps() lists of micro_batch indices.
  std::vector<std::vector<int64_t>> rank_micro_batches(int64_t step) const;
  // The permutation of epoch `epoch` (cached: a step touches at most two epochs).
  const std::vector<int64_t>& permutation(int64_t epoch) const;

 private:
  std::vector<int64_t> lengths_;
  SamplerOptions o_;
  int accumulation_ = 1;
  mutable std::map<int64_t, std::vector<int64_t>> cache_;
};

// The accumulation steps for a configuration, or a mg::Error (BadInput) naming
// <section>.global_batch with a hint listing valid values. Used to check before compute.
int accumulation_steps_for(int global_batch, int micro_batch, int world_size,
                           const std::string& section = "finetune");

}  // namespace mg
