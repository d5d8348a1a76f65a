#include "trainer/finetune/schedule.h"

#include <algorithm>
#include <cmath>

namespace mg {

double LrSchedule::at(int64_t step) const {
  if (step < warmup_steps) return lr * double(step + 1) / double(warmup_steps);
  if (!cosine) return lr;
  const double span = double(std::max<int64_t>(1, total_steps - warmup_steps));
  const double p = std::clamp(double(step - warmup_steps) / span, 0.0, 1.0);
  return min_lr + (lr - min_lr) * 0.5 * (1.0 + std::cos(M_PI * p));
}

}  // namespace mg
