#pragma once
// `tokenize:` — motions.h5 -> codes.h5 with the VQ-VAE encoder (docs/method.md#tokenization).
#include <string>
#include <vector>

namespace mg {

struct TokenizeOptions {
  std::string output = "codes.h5";  // relative to run.work_dir
  // "floor": frames [0, floor(T/d)*d) of every clip, d = frames per code (ours: the
  // reference takes one unseeded random offset in [0, T mod d]; we keep frame 0 so the
  // codes are reproducible and align with captions that start at 0).
  std::string crop = "floor";
  // Extra random crops per clip (augmentation, seeded by run.seed): length uniform over
  // the multiples of d in [crop_min_frames, floor(T/d)*d], offset uniform in [0, T-length].
  int augment_crops = 0;
  int crop_min_frames = 40;
  int batch_frames = 8192;  // frames encoded per forward (clips grouped by length)
};

}  // namespace mg
