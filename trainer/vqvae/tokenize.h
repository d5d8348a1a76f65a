#pragma once
// `tokenize`: motions.h5 -> codes.h5 with the VQ-VAE encoder
// (docs/method.md#tokenization). No torch types here, so the pipeline's stage files stay
// cheap to compile.
#include <cstdint>
#include <string>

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

}  // namespace mg
