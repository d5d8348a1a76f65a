#pragma once
// Learning-rate schedule: linear warm-up, then constant or cosine decay.
//   step < warmup:  lr * (step + 1) / warmup      (the first step already moves; the
//                                                 reference's first step ran at lr 0)
//   constant:       lr
//   cosine:         min_lr + (lr - min_lr) * (1 + cos(pi * p)) / 2,
//                   p = (step - warmup) / max(1, total - warmup), clamped to [0, 1]
// `step` counts optimizer steps from 0.
#include <cstdint>
#include <string>

namespace mg {

struct LrSchedule {
  double lr = 3e-3;
  double min_lr = 0.0;
  int64_t warmup_steps = 100;
  int64_t total_steps = 585;
  bool cosine = false;

  double at(int64_t step) const;
};

}  // namespace mg
