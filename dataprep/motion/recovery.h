#pragma once
// Positions from features (MOTION_FEATURES.md section 6).
#include <array>
#include <cstdint>
#include <vector>

#include "dataprep/motion/skeleton.h"

namespace mg {

// (rows, D) features -> (rows, J, 3) joints from the ric group (float32 arithmetic as
// upstream). J is derived from D = 12J - 1.
std::vector<float> recover_from_ric(const float* features, int64_t rows, int dim);
// Forward kinematics of the rot group with the target offsets.
std::vector<float> recover_from_rot(const float* features, int64_t rows, int dim,
                                    const Skeleton& sk,
                                    const std::vector<std::array<double, 3>>& offsets);

}  // namespace mg
