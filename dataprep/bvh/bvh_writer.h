#pragma once
// Joint positions (T, 22, 3) on the HumanML3D/SMPL layout, metres -> a BVH file that opens
// in Blender (File > Import > Motion Capture, scale 1: units are metres).
//
// Hierarchy: the SMPL-22 tree (docs/motion-representation.md#humanml3d-skeleton) with joint names
// Pelvis, L_Hip, ... (the "smpl22" profile of bvh_reader.h, so read_bvh_clip reads it back), plus
// four zero-offset helper joints L_HipRoot, R_HipRoot (under Pelvis) and L_CollarRoot,
// R_CollarRoot (under Spine3), explained below. The root has 6 channels (Xposition
// Yposition Zposition Zrotation Xrotation Yrotation), every other joint 3 (Zrotation
// Xrotation Yrotation); the five leaves (feet, head, wrists) end in an End Site 5 cm along
// their rest direction and write zero rotations (nothing below them).
//
// Rest pose (OFFSETs), bone lengths from the first frame:
// * children of the two branching joints (pelvis -> hips, spine1; spine3 -> neck,
//   collars) keep their first-frame vectors, expressed in the branching joint's body frame
//   (y = up child, x = left-minus-right sibling, z = x cross y), so the rest pose stands
//   upright facing +Z;
// * every other bone: first-frame length times smpl22_rest_direction() (a standing pose).
//
// Rotations by swing IK, per frame:
// * a branching joint's global rotation is its body frame: exact for the up child (spine1,
//   neck);
// * the side children (hips, collars) hang from a helper joint whose rotation swings the
//   rest offset onto the current bone. HumanML3D's own model gives every chain-start bone
//   its own rotation (recover_from_rot, docs/motion-representation.md#recover_from_rot), and
//   CMU's hips hang from separately rotating joints, so the side bones are not rigid with the
//   up bone in general; for rigid (SMPL FK) data the helper rotations are the identity;
// * every other joint a with child b: G_a = G_parent * between(rest_b, G_parent^T d_b),
//   the minimal arc of docs/motion-representation.md#local-rotations taken in the parent's
//   frame, so limbs follow the body's turn instead of twisting; local = G_parent^T * G_a.
// Twist about a bone is unobservable from positions, so the minimal arc sets it. Positions
// are reproduced exactly when bone lengths are constant (round trip through
// read_bvh_clip: ~1e-6 m, the file's 6 decimals); otherwise each bone keeps its direction
// and its first-frame length.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace mg {

// Joint names written and read back (index = SMPL joint,
// docs/motion-representation.md#humanml3d-skeleton).
const std::array<const char*, 22>& smpl22_bvh_names();
// Unit rest direction parent -> joint of a standing person facing +Z, left = +X (approximate
// SMPL rest pose, hand-set; entry 0 unused). Also the synthetic generator's rest pose.
const std::array<std::array<double, 3>, 22>& smpl22_rest_direction();

// BVH text for `frames` frames of (T, 22, 3) metre positions at `fps`. Throws mg::Error
// (BadInput) for a size mismatch, T < 1, non-finite values, or a zero-length bone.
std::string smpl22_to_bvh(const std::vector<double>& positions, int64_t frames,
                          double fps = 20.0);
// Writes smpl22_to_bvh(...) to `path` atomically.
void write_bvh(const std::string& path, const std::vector<double>& positions, int64_t frames,
               double fps = 20.0);

}  // namespace mg
