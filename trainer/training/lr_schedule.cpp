#include "trainer/training/lr_schedule.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace mg {

double LrSchedule::at(int64_t step) const {
  if (step < warmup_steps) return lr * double(step + 1) / double(warmup_steps);
  switch (decay) {
    case Decay::Constant:
      return lr;
    case Decay::Cosine: {
      const double span = double(std::max<int64_t>(1, total_steps - warmup_steps));
      const double p = std::clamp(double(step - warmup_steps) / span, 0.0, 1.0);
      return min_lr + (lr - min_lr) * 0.5 * (1.0 + std::cos(M_PI * p));
    }
    case Decay::MultiStep: {
      double v = lr;
      for (int64_t m : milestones)
        if (step >= m) v *= gamma;
      return v;
    }
  }
  return lr;
}

LrSchedule::Decay parse_decay(const std::string& name, const std::string& field) {
  if (name == "constant") return LrSchedule::Decay::Constant;
  if (name == "cosine") return LrSchedule::Decay::Cosine;
  if (name == "multistep") return LrSchedule::Decay::MultiStep;
  throw bad_input("unknown schedule '" + name + "'").field(field).hint("constant | cosine | multistep");
}

}  // namespace mg
