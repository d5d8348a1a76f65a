#pragma once
// The LoRA parameters of a model laid out end to end in one flat fp32 index space, so
// that the gradient sync, the optimizer and the checkpoints work on plain arrays:
//   [ param 0 (numel_0) | param 1 (numel_1) | ... ]  (model.lora_parameters() order)
// gather/scatter copy between the model's tensors (any device) and host arrays; they
// allocate nothing per call beyond torch's view headers.
#include <torch/torch.h>

#include <string>
#include <utility>
#include <vector>

namespace mg {

class FlatLora {
 public:
  struct Slot {
    std::string name;             // PEFT name from lora_parameters()
    torch::Tensor param;          // the model's tensor (fp32, any device)
    std::vector<int64_t> shape;
    size_t offset = 0, numel = 0; // position in the flat space
  };

  // Throws mg::Error (Internal) when a parameter is not fp32 or none exist.
  explicit FlatLora(std::vector<std::pair<std::string, torch::Tensor>> params);

  size_t size() const { return size_; }
  const std::vector<Slot>& slots() const { return slots_; }

  // dst[0..size) <- the parameters' current values.
  void read_params(float* dst) const;
  // The parameters <- src[0..size).
  void write_params(const float* src);
  // dst[0..size) <- the accumulated gradients (zeros where a parameter has none).
  void read_grads(float* dst) const;
  // Resets every gradient to zero (keeps the grad tensors: no reallocation).
  void zero_grads();

 private:
  std::vector<Slot> slots_;
  size_t size_ = 0;
};

}  // namespace mg
