#pragma once
// The individual steps of the extraction (docs/motion-representation.md#extraction) on contiguous
// arrays, exposed so tests can check each against the released data and negative
// controls can switch a quirk off. FeatureExtractor chains them; callers normally use
// extract_features() instead.
#include <array>
#include <cstdint>
#include <vector>

#include "dataprep/motion/skeleton.h"

namespace mg {

// Retargeting, closed form (docs/motion-representation.md#retargeting): in (T, J, 3) -> out
// (T, J, 3), both float64. Scale from frame 0's two scale bones, root scaled about the world
// origin, every bone re-lengthened along its per-frame direction in chain order. `in` may be
// float or double.
template <class T>
void retarget_skeleton(const T* in, int64_t frames, const Skeleton& sk,
                       const std::vector<std::array<double, 3>>& offsets, double* out);

// Floor, XZ origin (docs/motion-representation.md#floor-and-origin) in place on pos (T, J, 3)
// float64, then writes the faced float32 positions G (T, J, 3).
void canonicalize(double* pos, int64_t frames, const Skeleton& sk, float* global);

// Root rotations r (T, 4) from G (docs/motion-representation.md#root-rotation). The switches exist
// only for the negative controls of check C-07n (docs/motion-representation.md#checks); extraction
// always uses the defaults (the quirks).
struct RootRotationOptions {
  bool hip_sign_quirk = true;   // across = (l_hip - r_hip) + (r_sh - l_sh), step 1 of #root-rotation
  bool smooth = true;           // Gaussian sigma 20, radius 80, mode "nearest"
  bool identity_first = true;   // r[0] = identity (step 5 of #root-rotation)
};
// `scratch` is resized as needed (at least 4T + 160 doubles; never shrunk).
void root_rotations(const float* global, int64_t frames, const Skeleton& sk, float* rot,
                    std::vector<double>& scratch, const RootRotationOptions& opts = {});

// The 161 normalized Gaussian weights w_k, k = -80..80 (sigma 20, truncate 4).
const std::array<double, 161>& gaussian_weights();

// Contacts, local rotations, root channels, ric, vel (docs/motion-representation.md#foot-contacts
// ... #ric-positions-and-velocities): writes the feature rows t = 0..T-2, out (T-1, 12J-1), from G
// (T, J, 3) and r (T, 4).
void assemble_rows(const float* global, const float* rot, int64_t frames, const Skeleton& sk,
                   float* out);

// Local rotations for one frame (docs/motion-representation.md#local-rotations): loc[j] (J, 4) of
// frame positions g (J, 3) with root rotation r (4). loc[0] is set to r.
void local_rotations(const float* g, const float* r, const Skeleton& sk, float* loc);

}  // namespace mg
