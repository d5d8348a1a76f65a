#pragma once
// Pose conditions from motion files: a clip (.npy features (T, D) or joints (T, J, 3),
// or a BVH file) is brought to normalized features, encoded with the VQ-VAE, and the
// codes covering the requested frames are taken (code i covers frames [4i, 4i+4)).
#include <cstdint>
#include <string>
#include <vector>

#include "trainer/vqvae/vqvae_options.h"

namespace mg {

struct MotionEncoderSetup {
  std::string vqvae_weights;
  VqvaeModelOptions model;
  std::vector<float> mean, std;  // the VQ-VAE's normalization (motions.h5 /mean, /std)
  std::string skeleton = "humanml3d";
  std::string device = "cpu";
};

// All codes of the clip in `path` (features are floored to a multiple of 4 frames).
// mg::Error (BadInput) naming the file for an unknown extension, wrong shapes, a BVH
// with an unknown skeleton, or a clip shorter than one code.
std::vector<int64_t> encode_motion_file(const std::string& path, const MotionEncoderSetup& setup);

// The codes at the given frames (deduplicated, in temporal order); mg::Error naming
// the frame when it is outside the clip.
std::vector<int64_t> codes_at_frames(const std::vector<int64_t>& codes,
                                     const std::vector<int64_t>& frames, int downsample,
                                     const std::string& source);

}  // namespace mg
