#pragma once
// VQ-VAE weights on disk, as safetensors with the reference names (docs/formats.md#vq-vae-weights):
// `vqvae.encoder.model.0.weight` ... `vqvae.quantizer.codebook`, all F32. A converted
// T2M-GPT / MotionGPT checkpoint loads with no renaming. Loading is strict: every name
// and shape is checked and all problems are reported at once.
// Training checkpoints add the quantizer's EMA state under `vqvae.quantizer.code_sum`
// (K, D), `vqvae.quantizer.code_count` (K) and `vqvae.quantizer.initialized` (1).
#include <torch/torch.h>

#include <map>
#include <string>
#include <vector>

#include "trainer/vqvae/vqvae_model.h"

namespace mg {

class SafetensorsFile;

// Result of matching a file against a model: empty lists = a perfect match.
struct WeightMatch {
  std::vector<std::string> missing;     // in the model, not in the file
  std::vector<std::string> unexpected;  // in the file, not in the model
  std::vector<std::string> mismatched;  // "name: file [a, b] vs model [c, d]" (shape or dtype)
  bool ok() const { return missing.empty() && unexpected.empty() && mismatched.empty(); }
  std::string summary() const;           // one line per problem, at most a few of each
};

// The feature dimension stored in a weight file (shape[1] of vqvae.encoder.model.0.weight).
// Throws mg::Error (BadInput) naming the file when the tensor is absent or malformed.
int weights_feature_dim(const SafetensorsFile& file);

// Compares `file` with the model's reference tensors. `extra_ok` are names the file may
// hold beyond them (the checkpoint's quantizer state).
WeightMatch match_weights(const SafetensorsFile& file, Vqvae& model,
                          const std::vector<std::string>& extra_ok = {});

// Builds a model for `path` (feature dim from the file, sizes from `opts`) on `device` and
// loads it strictly; throws mg::Error (BadInput) naming the file, with every missing,
// unexpected or mis-shaped tensor and a hint on the vqvae.model sizes.
Vqvae load_vqvae(const std::string& path, const VqvaeModelOptions& opts,
                 const torch::Device& device);

// Writes the 67 reference tensors (no EMA state) atomically, with `metadata`.
void save_reference_weights(Vqvae& model, const std::string& path,
                            const std::map<std::string, std::string>& metadata);

// Checkpoint form: reference tensors + quantizer EMA state (so resume does not reset it),
// with the trainer's `metadata`; loading returns the file's metadata.
void save_model_state(Vqvae& model, const std::string& path, const std::map<std::string, std::string>& metadata);
std::map<std::string, std::string> load_model_state(Vqvae& model, const std::string& path);

// Copies one F32 tensor of `file` into `dst` (same shape), on dst's device.
void copy_tensor(const SafetensorsFile& file, const std::string& name, torch::Tensor dst);

// The names beyond the reference set that a training checkpoint holds.
const std::vector<std::string>& quantizer_state_names();

}  // namespace mg
