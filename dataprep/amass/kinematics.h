#pragma once
// Forward kinematics of an SMPL-style kinematic tree from axis-angle joint rotations,
// as the SMPL family's lbs computes the posed joints (docs/motion-representation.md#from-amass-to-joints):
//   R_j = Rodrigues(theta_j)                  local rotation of joint j
//   G_0 = (R_0, rest_0),  G_j = G_parent(j) * (R_j, rest_j - rest_parent(j))
//   posed_j = translation of G_j
// Joints are computed in index order, so every parent must precede its child.
namespace mg {

// Rotation matrix (row-major 3x3) of the axis-angle vector v: R = I + sin(t) K + (1 -
// cos(t)) K^2 with t = |v|, K the cross-product matrix of v / t; I for t < 1e-12.
void rodrigues(const double v[3], double R[9]);

// One frame: `joints` joints, parents[0] = -1, `rest` (J, 3) rest positions,
// `axis_angles` (J, 3), `out` (J, 3) posed positions (no global translation).
// `global` (J, 9) is the caller's scratch for the joints' global rotations.
void posed_joint_positions(const int* parents, int joints, const double* rest,
                           const double* axis_angles, double* out, double* global);

}  // namespace mg
