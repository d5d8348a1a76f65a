#pragma once
// The learning-rate schedule of every recipe. `step` is the number of optimizer steps
// completed before the one being taken (0 for the first update):
//   step < warmup_steps:  lr * (step + 1) / warmup_steps   (the first update already moves)
//   constant:             lr
//   cosine:               min_lr + (lr - min_lr) * (1 + cos(pi * p)) / 2,
//                         p = (step - warmup) / max(1, total_steps - warmup), clamped to [0, 1]
//   multistep:            lr * gamma^k, k = number of milestones <= step
// docs/method.md#learning-rate-schedules compares this with the reference schedules.
#include <cstdint>
#include <string>
#include <vector>

namespace mg {

struct LrSchedule {
  enum class Decay { Constant, Cosine, MultiStep };
  double lr = 1e-3;
  int64_t warmup_steps = 0;
  Decay decay = Decay::Constant;
  double min_lr = 0.0;               // cosine floor
  int64_t total_steps = 0;           // cosine horizon
  std::vector<int64_t> milestones;   // multistep: completed-step counts where lr *= gamma
  double gamma = 0.1;

  double at(int64_t step) const;
  // True when at() depends on total_steps (so a run may not be extended on resume).
  bool depends_on_total_steps() const { return decay == Decay::Cosine; }
};

// "constant" | "cosine" | "multistep"; mg::Error (BadInput) naming `field` otherwise.
LrSchedule::Decay parse_decay(const std::string& name, const std::string& field);

}  // namespace mg
