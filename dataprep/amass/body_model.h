#pragma once
// A SMPL-H body model file (the user's `model.npz`: male, female or neutral; never
// bundled, never downloaded), reduced to what joint positions need: the template mesh,
// the shape blend shapes, the joint regressor and the kinematic tree. Pose blend shapes
// and skinning weights move vertices, not joints, and are not read
// (docs/motion-representation.md#from-amass-to-joints).
#include <string>
#include <vector>

namespace mg {

struct BodyModel {
  std::string path;
  int vertices = 0;                 // V (6890 for SMPL-H)
  int joints = 0;                   // J (52 for SMPL-H)
  int shape_dims = 0;               // S: shape blend shapes stored (>= kBodyBetas)
  std::vector<double> v_template;   // (V, 3)
  std::vector<double> shapedirs;    // (V, 3, S)
  std::vector<double> j_regressor;  // (J, V), dense
  std::vector<int> parents;         // (J) parent of each joint, -1 for the root (joint 0)
};

// Betas the upstream step applies (the first 10 of an AMASS sequence's `betas`).
constexpr int kBodyBetas = 10;

// Reads and checks `path`: members v_template (V, 3), shapedirs (V, 3, S >= 10),
// J_regressor (J, V) and kintree_table (2, J) integers whose first row holds the parents
// (the root's entry, any value outside 0..J-1, e.g. 4294967295, means none; every other
// parent must precede its child). J must be 52 (SMPL-H: 22 body and 30 hand joints).
// Throws mg::Error (BadInput) naming the file, the member and what is wrong.
BodyModel load_body_model(const std::string& path);

// (J, 3) rest joints of the shaped body: J_regressor (v_template + shapedirs[..., :10] b),
// b = the first 10 of `betas` (fewer given: the rest are 0).
std::vector<double> shaped_rest_joints(const BodyModel& m, const std::vector<double>& betas);

}  // namespace mg
