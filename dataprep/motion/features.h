#pragma once
// HumanML3D / KIT-ML feature extraction (MOTION_FEATURES.md section 5), quirks included.
// Joints (T, J, 3) -> features (T-1, 12J-1). Plain C++ on contiguous arrays, no torch.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/motion/skeleton.h"

namespace mg {

struct ExtractedMotion {
  int64_t rows = 0;              // T - 1
  int dim = 0;                   // 12J - 1
  std::vector<float> features;   // (rows, dim)
};

// Runs the whole extraction: retarget to `offsets`, floor, XZ origin, initial facing,
// contacts, smoothed root rotation, local rotations, concatenation.
// `joints` is (frames, sk.joints, 3) row-major (float64; float32 callers convert).
// Throws mg::Error (BadInput) naming `clip_id` for T < 2, non-finite input, or a
// degenerate pose that would make the upstream code produce NaN.
ExtractedMotion extract_features(const std::vector<double>& joints, int64_t frames,
                                 const Skeleton& sk,
                                 const std::vector<std::array<double, 3>>& offsets,
                                 const std::string& clip_id = "clip");

}  // namespace mg
