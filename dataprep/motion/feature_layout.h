#pragma once
// Column layout of the (rows, 12J - 1) feature rows for a general joint count J
// (docs/motion-representation.md#feature-layout): root yaw step [0], root linear velocity [1, 2],
// root height [3], ric 3(J-1), rot 6(J-1), vel 3J, contacts 4.
#include <array>

namespace mg {

struct FeatureLayout {
  int joints = 0;     // J
  int dim = 0;        // 12J - 1
  int ric = 0;        // first ric column: 4
  int rot = 0;        // 4 + 3(J-1)
  int vel = 0;        // 4 + 9(J-1)
  int contacts = 0;   // 4 + 9(J-1) + 3J

  static FeatureLayout for_joints(int joints);
  // Throws mg::Error (BadInput) unless dim = 12J - 1 for some J >= 2.
  static FeatureLayout for_dim(int dim);

  // Joint j in 1..J-1, axis c in 0..2.
  int ric_index(int j, int c) const { return ric + 3 * (j - 1) + c; }
  // Joint j in 1..J-1, component k in 0..5 (M00, M10, M20, M01, M11, M21).
  int rot_index(int j, int k) const { return rot + 6 * (j - 1) + k; }
  // Joint j in 0..J-1, axis c in 0..2.
  int vel_index(int j, int c) const { return vel + 3 * j + c; }

  // Boundaries of the 7 statistics groups: group g is [starts[g], starts[g+1]).
  // Groups: yaw step, root linear velocity, root height, ric, rot, vel, contacts.
  static constexpr int kGroups = 7;
  std::array<int, kGroups + 1> group_starts() const {
    return {0, 1, 3, ric, rot, vel, contacts, dim};
  }
};

}  // namespace mg
