#pragma once
// Skeleton constants of the two datasets (docs/motion-representation.md#skeletons): parents, rest
// directions ("raw"), kinematic chains in processing order, face joints, foot joints,
// contact threshold, scale bones, fps. Plain data: no allocation after start-up.
#include <array>
#include <string>
#include <vector>

namespace mg {

struct Skeleton {
  std::string name;                         // "humanml3d" | "kit"
  int joints = 0;                           // J
  double fps = 0;                           // 20 | 12.5
  int feature_dim = 0;                      // 12*J - 1
  std::vector<int> parents;                 // (J), -1 for the root
  std::vector<std::array<double, 3>> raw;   // (J) unit rest direction parent -> joint
  std::vector<std::vector<int>> chains;     // kinematic chains, processing order
  std::array<int, 4> face_joints;           // (r_hip, l_hip, r_shoulder, l_shoulder) slots
  std::array<int, 2> foot_left, foot_right; // fid_l, fid_r
  double contact_threshold = 0;             // squared displacement per frame
  std::array<int, 2> scale_joints;          // bones parent(a)->a, parent(b)->b set the scale
  int min_rows = 0;                         // loader clip filter (40 / 24)
  // Left/right joint index pairs for mirroring (body joints).
  std::vector<std::array<int, 2>> mirror_pairs;
};

const Skeleton& humanml3d_skeleton();
const Skeleton& kit_skeleton();
// By name ("humanml3d" / "kit"); throws mg::Error (BadInput) for another name.
const Skeleton& skeleton_by_name(const std::string& name);

// Target offsets (J, 3): offset[j] = len[j] * raw[j] with len from a target frame
// `target` (J, 3) of the dataset's target skeleton (docs/motion-representation.md#retargeting).
std::vector<std::array<double, 3>> target_offsets(const Skeleton& sk,
                                                  const std::vector<double>& target);
// HumanML3D's target offsets (from clip 000021 frame 0; the bone lengths of
// docs/motion-representation.md#humanml3d-skeleton).
const std::vector<std::array<double, 3>>& humanml3d_target_offsets();

}  // namespace mg
