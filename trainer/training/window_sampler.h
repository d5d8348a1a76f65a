#pragma once
// Fixed-length training windows of motion clips (the VQ-VAE, the evaluator's movement
// autoencoder) as a pure function of (seed, step): the data position needs no state
// beyond the step number, so a resumed run draws exactly the windows an uninterrupted
// one would.
//
// Sample g = (step-1)*batch + i of the run takes clip perm_e[g mod n] with
// e = g div n and perm_e = epoch_permutation(n, seed, e) of the n eligible clips
// (uniform over motions, shuffled per epoch: docs/method.md#vq-vae-training); its window
// offset is uniform in [0, rows - window] from a stream keyed by (seed, step). Unlike
// the reference's drop_last, an epoch's remainder continues into the next epoch, so a
// step always has a full batch even when there are fewer clips than the batch size.
#include <cstdint>
#include <vector>

namespace mg {

struct WindowRef {
  int64_t clip = 0;    // index into motions.h5 /ids
  int64_t offset = 0;  // first row of the window
};

class WindowSampler {
 public:
  // `clips` are the eligible clip indices (train split, rows >= window), `rows[i]` the
  // row count of clips[i].
  WindowSampler(std::vector<int64_t> clips, std::vector<int64_t> rows, int window, int batch,
                uint64_t seed);
  std::vector<WindowRef> batch_at(int64_t step);  // step >= 1
  int64_t eligible() const { return int64_t(clips_.size()); }

 private:
  const std::vector<int64_t>& permutation(int64_t epoch);
  std::vector<int64_t> clips_, rows_;
  int window_, batch_;
  uint64_t order_seed_, offset_seed_;  // streams of the epoch orders and of the offsets
  int64_t cached_epoch_ = -1;
  std::vector<int64_t> perm_;  // (n) positions into clips_ for cached_epoch_
};

}  // namespace mg
