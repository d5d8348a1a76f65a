// Skeleton constants and target offsets (docs/motion-representation.md#skeletons, #retargeting).
#include "dataprep/motion/skeleton.h"

#include <cmath>

#include "core/error.h"

namespace mg {
namespace {

constexpr double kL = 1, kR = -1;  // raw x directions: left is +X, right is -X

Skeleton make_humanml3d() {
  Skeleton s;
  s.name = "humanml3d";
  s.joints = 22;
  s.fps = 20;
  s.feature_dim = 263;
  s.parents = {-1, 0, 0, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 9, 9, 12, 13, 14, 16, 17, 18, 19};
  const std::array<double, 3> up{0, 1, 0}, down{0, -1, 0}, fwd{0, 0, 1};
  s.raw = {{0, 0, 0}, {kL, 0, 0}, {kR, 0, 0}, up,   down, down, up,   down,
           down,      up,         fwd,        fwd,  up,   {kL, 0, 0}, {kR, 0, 0}, fwd,
           down,      down,       down,       down, down, down};
  s.chains = {{0, 2, 5, 8, 11}, {0, 1, 4, 7, 10}, {0, 3, 6, 9, 12, 15},
              {9, 14, 17, 19, 21}, {9, 13, 16, 18, 20}};
  s.face_joints = {2, 1, 17, 16};
  s.foot_left = {7, 10};
  s.foot_right = {8, 11};
  s.contact_threshold = 0.002;
  s.scale_joints = {5, 8};
  s.min_rows = 40;
  s.mirror_pairs = {{1, 2}, {4, 5}, {7, 8}, {10, 11}, {13, 14}, {16, 17}, {18, 19}, {20, 21}};
  return s;
}

Skeleton make_kit() {
  Skeleton s;
  s.name = "kit";
  s.joints = 21;
  s.fps = 12.5;
  s.feature_dim = 251;
  s.parents = {-1, 0, 1, 2, 3, 3, 5, 6, 3, 8, 9, 0, 11, 12, 13, 14, 0, 16, 17, 18, 19};
  const std::array<double, 3> up{0, 1, 0}, down{0, -1, 0}, fwd{0, 0, 1};
  s.raw = {{0, 0, 0}, up,   up,   up,   up,   {kL, 0, 0}, down, down,
           {kR, 0, 0}, down, down, {kL, 0, 0}, down, down, fwd, fwd,
           {kR, 0, 0}, down, down, fwd,  fwd};
  s.chains = {{0, 11, 12, 13, 14, 15}, {0, 16, 17, 18, 19, 20}, {0, 1, 2, 3, 4},
              {3, 5, 6, 7}, {3, 8, 9, 10}};
  // Upstream slot labels disagree with the MMM names
  // (docs/motion-representation.md#kit-ml-skeleton); only the indices matter.
  s.face_joints = {11, 16, 5, 8};
  s.foot_left = {19, 20};
  s.foot_right = {14, 15};
  s.contact_threshold = 0.05;
  s.scale_joints = {17, 18};
  s.min_rows = 24;
  s.mirror_pairs = {{5, 8}, {6, 9}, {7, 10}, {11, 16}, {12, 17}, {13, 18}, {14, 19}, {15, 20}};
  return s;
}

}  // namespace

const Skeleton& humanml3d_skeleton() {
  static const Skeleton s = make_humanml3d();
  return s;
}

const Skeleton& kit_skeleton() {
  static const Skeleton s = make_kit();
  return s;
}

const Skeleton& skeleton_by_name(const std::string& name) {
  if (name == "humanml3d") return humanml3d_skeleton();
  if (name == "kit") return kit_skeleton();
  throw bad_input("unknown skeleton '" + name + "'").hint("expected humanml3d or kit");
}

std::vector<std::array<double, 3>> target_offsets(const Skeleton& sk,
                                                  const std::vector<double>& target) {
  if (target.size() != size_t(sk.joints) * 3)
    throw bad_input("target frame has " + std::to_string(target.size()) + " values, expected " +
                    std::to_string(sk.joints * 3) + " (" + std::to_string(sk.joints) +
                    " joints x 3) for skeleton " + sk.name);
  std::vector<std::array<double, 3>> off(sk.joints, {0, 0, 0});
  for (int j = 1; j < sk.joints; ++j) {
    int p = sk.parents[j];
    double dx = target[3 * j] - target[3 * p], dy = target[3 * j + 1] - target[3 * p + 1],
           dz = target[3 * j + 2] - target[3 * p + 2];
    double len = std::sqrt(dx * dx + dy * dy + dz * dz);
    for (int c = 0; c < 3; ++c) off[j][c] = len * sk.raw[j][c];
  }
  return off;
}

const std::vector<std::array<double, 3>>& humanml3d_target_offsets() {
  // Bone lengths (docs/motion-representation.md#humanml3d-skeleton): |S[j] - S[parent(j)]| of clip
  // 000021, frame 0 (metres).
  static const std::vector<std::array<double, 3>> off = [] {
    const double len[22] = {0,           0.103073968, 0.109883368, 0.131568243, 0.393623201,
                            0.390188226, 0.143190215, 0.432433081, 0.425643345, 0.057364735,
                            0.143381819, 0.149419073, 0.219360053, 0.137486768, 0.143382833,
                            0.103039219, 0.131614046, 0.122984378, 0.256840005, 0.263091744,
                            0.266011722, 0.269876403};
    const Skeleton& sk = humanml3d_skeleton();
    std::vector<std::array<double, 3>> o(22);
    for (int j = 0; j < 22; ++j)
      for (int c = 0; c < 3; ++c) o[j][c] = len[j] * sk.raw[j][c];
    return o;
  }();
  return off;
}

}  // namespace mg
