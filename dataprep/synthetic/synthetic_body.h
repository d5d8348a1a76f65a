#pragma once
// The synthetic generator's body: a pose (local joint rotations + root placement) on the
// HumanML3D target skeleton, forward kinematics with the feet locked to the ground, and
// the per-clip random stream. Internal to dataprep/synthetic.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/random.h"
#include "dataprep/bvh/mat3.h"

namespace mg::synth {

constexpr double kFps = 20.0;
constexpr int kJ = 22;

// SMPL joint indices used by the motion builders (docs/motion-representation.md#humanml3d-skeleton).
enum Joint : int {
  kPelvis = 0, kLHip = 1, kRHip = 2, kSpine1 = 3, kLKnee = 4, kRKnee = 5, kSpine2 = 6,
  kLAnkle = 7, kRAnkle = 8, kSpine3 = 9, kLFoot = 10, kRFoot = 11, kNeck = 12,
  kLCollar = 13, kRCollar = 14, kHead = 15, kLShoulder = 16, kRShoulder = 17,
  kLElbow = 18, kRElbow = 19, kLWrist = 20, kRWrist = 21
};

// One frame's pose. local[j] rotates the bones from j to its children (the BVH
// convention), in j's parent frame; the rest pose (all identity) is smpl22_rest_direction().
// Axes of the body frame: +X left, +Y up, +Z forward, so flexing a hip forward by a is
// rot_x(-a) and raising the left arm sideways by b is rot_z(+b).
struct Pose {
  std::array<rot3::Mat3, kJ> local;
  double heading = 0;   // root yaw ψ: facing (sin ψ, 0, cos ψ), radians
  double x = 0, z = 0;  // root ground position (metres)
  double lift = 0;      // height of the lowest foot joint above the ground (jumps)
  Pose();
};

// Composes a rotation onto joint j's local rotation: local[j] = local[j] * r.
void turn(Pose* p, int j, const rot3::Mat3& r);
inline rot3::Mat3 rot_x(double a) { return rot3::axis_rotation(0, a); }
inline rot3::Mat3 rot_y(double a) { return rot3::axis_rotation(1, a); }
inline rot3::Mat3 rot_z(double a) { return rot3::axis_rotation(2, a); }

// Forward kinematics of `pose` into out[0..66) (22 x 3, metres): root at (x, ·, z),
// then the whole body shifted vertically so the lowest foot joint (ankles, feet) is at
// y = lift.
void pose_to_positions(const Pose& pose, double* out);

// The random stream of one clip (or of one family's split shuffle): a keyed
// core/random.h stream, the same on every platform.
class Rng : public SplitMix64 {
 public:
  Rng(uint64_t seed, uint64_t family, uint64_t index) : SplitMix64(seed, {family, index}) {}
  Rng(uint64_t seed, std::initializer_list<uint64_t> key) : SplitMix64(seed, key) {}
  int pick(int n) { return int(below(uint64_t(n))); }  // [0, n)
};

// Smooth 0 -> 1 over u in [0, 1] (clamped), zero slope at both ends.
double smoothstep(double u);
// 0 -> 1 -> 0 bump over u in [0, 1] (clamped): sin^2(pi u).
double bump(double u);
// "once", "twice", "three times", ...
std::string times_word(int n);
// "two", "three", ...
std::string number_word(int n);

}  // namespace mg::synth
