#pragma once
// `decode`: motion codes -> the VQ-VAE decoder -> de-normalized features -> joint
// positions (docs/method.md#decoding). No torch types here, so callers stay cheap to
// compile.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "trainer/vqvae/vqvae_options.h"

namespace mg {

struct DecodedMotion {
  int64_t frames = 0;
  int feature_dim = 0, joints = 0;
  std::vector<float> features;  // (frames, feature_dim) de-normalized
  std::vector<float> positions; // (frames, joints, 3) from recover_from_ric, metres
};

// A loaded decoder, for decoding many sequences with one weight load.
class MotionDecoder {
 public:
  // Loads `weights_path` strictly (sizes from `model`) on `device`, and checks mean/std
  // against its feature dim; mg::Error (BadInput) naming the file otherwise.
  MotionDecoder(const std::string& weights_path, const VqvaeModelOptions& model, std::vector<float> mean,
                std::vector<float> std, const std::string& device = "cpu");
  ~MotionDecoder();
  MotionDecoder(MotionDecoder&&) noexcept;
  MotionDecoder& operator=(MotionDecoder&&) noexcept;

  // Codes (each in [0, nb_code), at least one) -> motion; mg::Error (BadInput) naming
  // `field` and the index of a code out of range.
  DecodedMotion decode(const std::vector<int64_t>& codes, const std::string& field = "codes") const;
  // The round trip codes -> decoder -> encoder: per code position i, the squared
  // distance between the encoder's latent of the decoded motion there and codebook
  // vector codes[i] (0 where the motion holds that code's pose as the encoder sees it).
  // Codes as decode() checks them.
  std::vector<double> round_trip_distance(const std::vector<int64_t>& codes) const;
  int feature_dim() const;
  int nb_code() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One-off: MotionDecoder(weights_path, model, mean, std, device).decode(codes).
DecodedMotion decode_motion(const std::string& weights_path, const VqvaeModelOptions& model,
                            const std::vector<int64_t>& codes, const std::vector<float>& mean,
                            const std::vector<float>& std, const std::string& device = "cpu");

}  // namespace mg
