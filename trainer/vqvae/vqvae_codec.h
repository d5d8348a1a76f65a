#pragma once
// Using trained (or imported) VQ-VAE weights: `tokenize` (motions.h5 -> codes.h5, spec
// 2.5), `decode` (codes -> features + joints, spec 6 "Decoding") and `vqvae-import`
// (strict check of a converted checkpoint). No torch types here, so the pipeline's
// stage files stay cheap to compile.
#include <cstdint>
#include <string>
#include <vector>

#include "trainer/vqvae/tokenize_options.h"
#include "trainer/vqvae/vqvae_options.h"

namespace mg {

struct TokenizeJob {
  std::string motions_path;   // motions.h5
  std::string weights_path;   // VQ-VAE safetensors (reference names)
  std::string output_path;    // codes.h5
  VqvaeModelOptions model;
  TokenizeOptions opts;
  uint64_t seed = 1234;       // augmentation crops only
  std::string device = "cpu";
  int threads = 0;
  std::string config_yaml;
};

struct TokenizeReport {
  int64_t clips = 0;        // clips of motions.h5
  int64_t sequences = 0;    // code sequences written (clips + crops - skipped)
  int64_t codes = 0;        // total codes
  int64_t skipped = 0;      // clips shorter than one code
  double seconds = 0;       // encoding time
};

// Encodes every clip of every split (mirrored ids included): frames [0, floor(T/d)*d)
// plus `opts.augment_crops` seeded random crops per clip. Writes codes.h5 atomically
// with the sha256 of the weights and of motions.h5. Throws mg::Error (BadInput) when the
// weights do not fit the model config or the motions' feature dim, or Mean/Std are bad.
TokenizeReport run_tokenize(const TokenizeJob& job);

struct DecodedMotion {
  int64_t frames = 0;
  int feature_dim = 0, joints = 0;
  std::vector<float> features;  // (frames, feature_dim) de-normalized
  std::vector<float> positions; // (frames, joints, 3) from recover_from_ric, metres
};

// Codes (each in [0, nb_code)) -> decoder -> de-normalize with mean/std -> joints.
DecodedMotion decode_motion(const std::string& weights_path, const VqvaeModelOptions& model,
                            const std::vector<int64_t>& codes, const std::vector<float>& mean,
                            const std::vector<float>& std, const std::string& device = "cpu");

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
