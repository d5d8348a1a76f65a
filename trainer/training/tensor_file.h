#pragma once
// Named fp32 tensors in one safetensors file, as every recipe's checkpoint writes them
// (model or adapter weights, optimizer moments). Tensors may live on any device.
#include <torch/torch.h>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace mg {

// Writes `tensors` (fp32) with `metadata` atomically.
void save_tensors(const std::string& path, const std::vector<std::pair<std::string, torch::Tensor>>& tensors,
                  const std::map<std::string, std::string>& metadata = {});
// Copies every tensor of `path` into the same-named destination (on its device) and
// returns the file's metadata. Strict: each name present as F32 with the destination's
// shape, and no other tensor in the file; else mg::Error (BadInput) naming file and tensor.
std::map<std::string, std::string> load_tensors(const std::string& path,
                                                const std::vector<std::pair<std::string, torch::Tensor>>& into);
// An integer metadata value; mg::Error (BadInput) naming the file when absent or not one.
int64_t metadata_int(const std::map<std::string, std::string>& metadata, const std::string& key,
                     const std::string& path);

}  // namespace mg
