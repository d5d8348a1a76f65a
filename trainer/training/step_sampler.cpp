#include "trainer/training/step_sampler.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "core/error.h"
#include "core/random.h"

namespace mg {

int accumulation_steps_for(int global_batch, int micro_batch, int world_size, const std::string& section) {
  const int64_t per_pass = int64_t(micro_batch) * world_size;
  if (global_batch % per_pass == 0) return int(global_batch / per_pass);
  int64_t below = (global_batch / per_pass) * per_pass, above = below + per_pass;
  std::string near = below > 0 ? std::to_string(below) + " or " + std::to_string(above)
                               : std::to_string(above);
  throw bad_input("global batch " + std::to_string(global_batch) +
                  " is not a multiple of micro_batch x ranks = " + std::to_string(micro_batch) +
                  " x " + std::to_string(world_size) + " = " + std::to_string(per_pass))
      .field(section + ".global_batch")
      .hint("use " + near + ", or change " + section + ".micro_batch or the number of ranks");
}

EpochSampler::EpochSampler(std::vector<int64_t> lengths, SamplerOptions options)
    : lengths_(std::move(lengths)), o_(options) {
  accumulation_ = accumulation_steps_for(o_.global_batch, o_.micro_batch, o_.world_size, o_.section);
  if (lengths_.empty()) throw bad_input("the training split has no examples").field(o_.section);
  if (o_.rank < 0 || o_.rank >= o_.world_size) throw internal_error("sampler rank out of range");
}

const std::vector<int64_t>& EpochSampler::permutation(int64_t epoch) const {
  auto it = cache_.find(epoch);
  if (it != cache_.end()) return it->second;
  while (cache_.size() >= 2) cache_.erase(cache_.begin());  // steps only move forward
  return cache_.emplace(epoch, epoch_permutation(examples(), o_.seed, epoch)).first->second;
}

int64_t EpochSampler::epoch_of_step(int64_t step) const {
  return step * o_.global_batch / examples();
}

std::vector<int64_t> EpochSampler::step_examples(int64_t step) const {
  const int64_t n = examples();
  std::vector<int64_t> out(size_t(o_.global_batch));
  for (int64_t j = 0; j < o_.global_batch; ++j) {
    const int64_t pos = step * o_.global_batch + j;
    out[size_t(j)] = permutation(pos / n)[size_t(pos % n)];
  }
  if (o_.group_by_length)
    std::stable_sort(out.begin(), out.end(), [this](int64_t a, int64_t b) {
      return lengths_[size_t(a)] > lengths_[size_t(b)];
    });
  return out;
}

std::vector<std::vector<int64_t>> EpochSampler::rank_micro_batches(int64_t step) const {
  const std::vector<int64_t> all = step_examples(step);
  std::vector<std::vector<int64_t>> micro(static_cast<size_t>(accumulation_));
  for (int k = 0; k < accumulation_; ++k) {
    const size_t first = size_t(k * o_.world_size + o_.rank) * size_t(o_.micro_batch);
    micro[size_t(k)].assign(all.begin() + long(first), all.begin() + long(first + size_t(o_.micro_batch)));
  }
  return micro;
}

}  // namespace mg
