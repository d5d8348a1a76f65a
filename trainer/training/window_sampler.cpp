#include "trainer/training/window_sampler.h"

#include "core/error.h"
#include "core/random.h"

namespace mg {

WindowSampler::WindowSampler(std::vector<int64_t> clips, std::vector<int64_t> rows, int window,
                             int batch, uint64_t seed)
    : clips_(std::move(clips)), rows_(std::move(rows)), window_(window), batch_(batch),
      order_seed_(seed_for(seed, {2})), offset_seed_(seed_for(seed, {1})) {
  if (clips_.empty() || clips_.size() != rows_.size())
    throw internal_error("WindowSampler needs at least one clip and one row count per clip");
}

const std::vector<int64_t>& WindowSampler::permutation(int64_t epoch) {
  if (epoch == cached_epoch_) return perm_;
  perm_ = epoch_permutation(int64_t(clips_.size()), order_seed_, epoch);
  cached_epoch_ = epoch;
  return perm_;
}

std::vector<WindowRef> WindowSampler::batch_at(int64_t step) {
  const int64_t n = eligible();
  SplitMix64 rng(offset_seed_, {uint64_t(step)});
  std::vector<WindowRef> out(static_cast<size_t>(batch_));
  for (int i = 0; i < batch_; ++i) {
    const int64_t g = (step - 1) * batch_ + i;
    const int64_t pos = permutation(g / n)[size_t(g % n)];
    const int64_t span = rows_[size_t(pos)] - window_ + 1;  // >= 1 for eligible clips
    out[size_t(i)] = {clips_[size_t(pos)], int64_t(rng.below(uint64_t(span)))};
  }
  return out;
}

}  // namespace mg
