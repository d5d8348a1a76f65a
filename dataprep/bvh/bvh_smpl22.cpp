// SMPL-22 tables of the BVH writer: joint names and a standing rest pose.
#include <cmath>

#include "dataprep/bvh/bvh_writer.h"

namespace mg {

const std::array<const char*, 22>& smpl22_bvh_names() {
  static const std::array<const char*, 22> kNames = {
      "Pelvis",   "L_Hip",      "R_Hip",      "Spine1",  "L_Knee",  "R_Knee",
      "Spine2",   "L_Ankle",    "R_Ankle",    "Spine3",  "L_Foot",  "R_Foot",
      "Neck",     "L_Collar",   "R_Collar",   "Head",    "L_Shoulder", "R_Shoulder",
      "L_Elbow",  "R_Elbow",    "L_Wrist",    "R_Wrist"};
  return kNames;
}

// Rounded, left/right-symmetric directions of the HumanML3D target frame (clip 000021
// frame 0, turned to face +Z): hips out and down, legs nearly vertical, feet forward,
// spine slightly curved, arms hanging with elbows a little back.
const std::array<std::array<double, 3>, 22>& smpl22_rest_direction() {
  static const std::array<std::array<double, 3>, 22> kDirs = [] {
    std::array<std::array<double, 3>, 22> d = {{
        {0, 0, 0},          {0.56, -0.82, -0.08}, {-0.56, -0.82, -0.08}, {0, 0.95, -0.30},
        {0.08, -1, 0},      {-0.08, -1, 0},       {0, 0.98, 0.18},       {-0.04, -1, -0.12},
        {0.04, -1, -0.12},  {0, 1, 0.05},         {0.25, -0.39, 0.88},   {-0.25, -0.39, 0.88},
        {0, 1, -0.08},      {0.56, 0.83, -0.08},  {-0.56, 0.83, -0.08},  {0, 0.68, 0.70},
        {0.99, -0.12, -0.10}, {-0.99, -0.12, -0.10}, {0.08, -0.99, -0.14}, {-0.08, -0.99, -0.14},
        {0.12, -0.94, 0.31},  {-0.12, -0.94, 0.31}}};
    for (int j = 1; j < 22; ++j) {
      const double n = std::sqrt(d[j][0] * d[j][0] + d[j][1] * d[j][1] + d[j][2] * d[j][2]);
      for (double& c : d[j]) c /= n;
    }
    return d;
  }();
  return kDirs;
}

}  // namespace mg
