// Pose forward kinematics on the HumanML3D target skeleton, the random stream, helpers.
#include "dataprep/synthetic/synthetic_body.h"

#include <algorithm>
#include <cmath>

#include "dataprep/bvh/bvh_writer.h"
#include "dataprep/motion/skeleton.h"

namespace mg::synth {
namespace {

struct Rest {
  std::array<int, kJ> parent;
  std::array<rot3::Vec3, kJ> offset;  // target length (HumanML3D skeleton table) * rest direction
};

const Rest& rest() {
  static const Rest r = [] {
    Rest x;
    const Skeleton& sk = humanml3d_skeleton();
    const auto& target = humanml3d_target_offsets();
    for (int j = 0; j < kJ; ++j) {
      x.parent[j] = sk.parents[j];
      x.offset[j] = rot3::scale(smpl22_rest_direction()[j], j ? rot3::norm(target[j]) : 0.0);
    }
    return x;
  }();
  return r;
}

}  // namespace

Pose::Pose() { local.fill(rot3::identity()); }

void turn(Pose* p, int j, const rot3::Mat3& r) { p->local[j] = rot3::mul(p->local[j], r); }

void pose_to_positions(const Pose& pose, double* out) {
  const Rest& r = rest();
  std::array<rot3::Mat3, kJ> g;
  std::array<rot3::Vec3, kJ> x;
  g[0] = rot3::mul(rot_y(pose.heading), pose.local[0]);
  x[0] = {0, 0, 0};
  for (int j = 1; j < kJ; ++j) {  // SMPL order: parents precede children
    const int p = r.parent[j];
    g[j] = rot3::mul(g[p], pose.local[j]);
    x[j] = rot3::add(x[p], rot3::apply(g[p], r.offset[j]));
  }
  double lowest = x[kLAnkle][1];
  for (int j : {kRAnkle, kLFoot, kRFoot}) lowest = std::min(lowest, x[j][1]);
  const rot3::Vec3 shift = {pose.x, pose.lift - lowest, pose.z};
  for (int j = 0; j < kJ; ++j)
    for (int a = 0; a < 3; ++a) out[j * 3 + a] = x[j][a] + shift[a];
}

double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3 - 2 * u);
}

double bump(double u) {
  u = std::clamp(u, 0.0, 1.0);
  const double s = std::sin(M_PI * u);
  return s * s;
}

std::string times_word(int n) {
  static const char* kWords[] = {"zero times", "once", "twice", "three times", "four times",
                                 "five times", "six times"};
  return n >= 0 && n <= 6 ? kWords[n] : std::to_string(n) + " times";
}

std::string number_word(int n) {
  static const char* kWords[] = {"zero", "one", "two", "three", "four", "five", "six"};
  return n >= 0 && n <= 6 ? kWords[n] : std::to_string(n);
}

}  // namespace mg::synth
