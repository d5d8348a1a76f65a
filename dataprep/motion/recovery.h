#pragma once
// Positions from features (docs/motion-representation.md#recovery).
#include <array>
#include <cstdint>
#include <vector>

#include "dataprep/motion/skeleton.h"

namespace mg {

// recover_root_rot_pos (docs/motion-representation.md#root-integration): the root yaw
// q[t] = (cos a[t], 0, sin a[t], 0) with a the running sum of dim 0 (a[0] = 0), and the root
// position p[t] integrated from dims 1-2 (un-rotated with q[t]*), p[t].y = dim 3. Float32
// arithmetic; the running sums accumulate in double like torch.cumsum on CPU.
struct RecoveredRoot {
  std::vector<float> quat;   // (rows, 4) q[t], (w, x, y, z)
  std::vector<float> pos;    // (rows, 3) p[t]
};
RecoveredRoot recover_root(const float* features, int64_t rows, int dim);

// (rows, D) features -> (rows, J, 3) joints from the ric group (float32 arithmetic as
// upstream). J is derived from D = 12J - 1.
std::vector<float> recover_from_ric(const float* features, int64_t rows, int dim);
// Forward kinematics of the rot group with the target offsets.
std::vector<float> recover_from_rot(const float* features, int64_t rows, int dim,
                                    const Skeleton& sk,
                                    const std::vector<std::array<double, 3>>& offsets);

}  // namespace mg
