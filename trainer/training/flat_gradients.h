#pragma once
// The gradients of a recipe's trainable parameters laid end to end in one flat fp32
// index space, so that the data-parallel sync is one allreduce of one host buffer:
//   [ param 0 (numel_0) | param 1 (numel_1) | ... ]   (the order given)
// gather/scatter copy between the parameters' .grad() tensors (any device) and a host
// array the caller owns (allocated once: nothing is allocated per step but view headers).
#include <torch/torch.h>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace mg {

class FlatGradients {
 public:
  // Throws mg::Error (Internal) when a parameter is not fp32 or none is given.
  explicit FlatGradients(std::vector<std::pair<std::string, torch::Tensor>> params);

  size_t size() const { return size_; }

  // dst[0..size) <- the accumulated gradients (zeros where a parameter has none).
  void gather(float* dst) const;
  // Every parameter's .grad() <- src[0..size) (created where absent).
  void scatter(const float* src);
  // Resets every gradient to zero in place.
  void zero();

 private:
  struct Slot {
    torch::Tensor param;
    std::vector<int64_t> shape;
    size_t offset = 0;
  };
  std::vector<Slot> slots_;
  size_t size_ = 0;
};

// L2 norm of a[0..n), accumulated in double in index order (bit-reproducible).
double l2_norm(const float* a, size_t n);
// a[i] *= s.
void scale(float* a, size_t n, float s);

}  // namespace mg
