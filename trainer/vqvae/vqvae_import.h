#pragma once
// `vqvae-import`: a converted T2M-GPT / MotionGPT checkpoint, checked strictly and
// written in the project's form (docs/formats.md#vq-vae-weights).
#include <cstdint>
#include <string>

#include "trainer/vqvae/vqvae_options.h"

namespace mg {

struct ImportReport {
  int feature_dim = 0;
  int64_t tensors = 0;
  int64_t parameters = 0;   // values in the conv weights and biases
  std::string sha256;       // of the source file
};

// Checks `source` against the model config (every name and shape; missing and unexpected
// tensors are reported together in one mg::Error) and writes it to `dest` in the
// project's form (reference names, metadata) atomically.
ImportReport import_vqvae(const std::string& source, const std::string& dest,
                          const VqvaeModelOptions& model);

}  // namespace mg
