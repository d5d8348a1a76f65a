#include "trainer/vqvae/window_sampler.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "core/error.h"
#include "trainer/vqvae/vqvae_model.h"

namespace mg {

WindowSampler::WindowSampler(std::vector<int64_t> clips, std::vector<int64_t> rows, int window,
                             int batch, uint64_t seed)
    : clips_(std::move(clips)), rows_(std::move(rows)), window_(window), batch_(batch), seed_(seed) {
  if (clips_.empty() || clips_.size() != rows_.size())
    throw internal_error("WindowSampler needs at least one clip and one row count per clip");
}

const std::vector<int64_t>& WindowSampler::permutation(int64_t epoch) {
  if (epoch == cached_epoch_) return perm_;
  perm_.resize(clips_.size());
  std::iota(perm_.begin(), perm_.end(), 0);
  std::mt19937_64 rng(mix_seed(mix_seed(seed_, 2), uint64_t(epoch)));
  // Fisher-Yates with our own draws: std::shuffle's use of the engine is not specified,
  // and the permutation must not change with the standard library.
  for (size_t i = perm_.size(); i > 1; --i) std::swap(perm_[i - 1], perm_[rng() % i]);
  cached_epoch_ = epoch;
  return perm_;
}

std::vector<WindowRef> WindowSampler::batch_at(int64_t step) {
  const int64_t n = eligible();
  std::mt19937_64 rng(mix_seed(mix_seed(seed_, 1), uint64_t(step)));
  std::vector<WindowRef> out(batch_);
  for (int i = 0; i < batch_; ++i) {
    const int64_t g = (step - 1) * batch_ + i;
    const int64_t pos = permutation(g / n)[g % n];
    const int64_t span = rows_[pos] - window_ + 1;  // >= 1 for eligible clips
    out[i] = {clips_[pos], int64_t(rng() % uint64_t(span))};
  }
  return out;
}

double vqvae_lr_at(int64_t step, double lr, int warmup, const std::vector<int>& milestones,
                   double gamma) {
  if (step < warmup) return lr * double(step + 1) / double(warmup + 1);
  double v = warmup > 0 ? lr * double(warmup) / double(warmup + 1) : lr;
  for (int m : milestones)
    if (step >= m) v *= gamma;
  return v;
}

}  // namespace mg
