#pragma once
// HumanML3D / KIT-ML feature extraction (docs/motion-representation.md#extraction), quirks included.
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

// The same extraction with reusable scratch buffers: no allocation per clip once the
// buffers have grown to the longest clip. One extractor per thread (not thread-safe).
class FeatureExtractor {
 public:
  // Copies `sk` and `offsets` (small), so temporaries are fine.
  FeatureExtractor(const Skeleton& sk, const std::vector<std::array<double, 3>>& offsets);

  // joints: (frames, sk.joints, 3) row-major; out: (frames - 1, sk.feature_dim).
  // Same errors as extract_features (`values` = number of doubles in `joints`, checked
  // against frames * J * 3).
  void extract(const double* joints, int64_t values, int64_t frames, float* out,
               const std::string& clip_id);
  void extract(const float* joints, int64_t values, int64_t frames, float* out,
               const std::string& clip_id);

 private:
  template <class T>
  void run(const T* joints, int64_t values, int64_t frames, float* out, const std::string& id);

  Skeleton sk_;
  std::vector<std::array<double, 3>> offsets_;   // (J) target offsets
  std::vector<double> pos_;      // (T, J, 3) retargeted, floored, origin-shifted (float64)
  std::vector<float> global_;    // (T, J, 3) G, canonical global positions (float32)
  std::vector<float> root_rot_;  // (T, 4) r[t] (w, x, y, z)
  std::vector<double> smooth_;   // scratch of root_rotations() (extraction_steps.h)
};

}  // namespace mg
