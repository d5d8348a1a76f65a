// Floor, XZ origin, initial facing (docs/motion-representation.md#floor-and-origin,
// #initial-facing). Positions stay float64 up to the facing rotation; the facing quaternion and the
// rotated positions G are float32, as upstream (qbetween_np / qrot_np go through float32 tensors).
#include <algorithm>
#include <cmath>

#include "dataprep/motion/extraction_steps.h"
#include "dataprep/motion/quaternion.h"

namespace mg {

void canonicalize(double* pos, int64_t frames, const Skeleton& sk, float* global) {
  const int64_t n = frames * sk.joints;
  double floor_y = pos[1];
  for (int64_t i = 0; i < n; ++i) floor_y = std::min(floor_y, pos[3 * i + 1]);
  const double ox = pos[0], oz = pos[2];
  for (int64_t i = 0; i < n; ++i) {
    pos[3 * i] -= ox;
    pos[3 * i + 1] -= floor_y;
    pos[3 * i + 2] -= oz;
  }
  // across = (r_hip - l_hip) + (r_sh - l_sh) at frame 0: points to the character's right.
  auto at = [&](int j) { return Vec3<double>{pos[3 * j], pos[3 * j + 1], pos[3 * j + 2]}; };
  const auto& f = sk.face_joints;
  Vec3<double> across = normalized((at(f[0]) - at(f[1])) + (at(f[2]) - at(f[3])));
  Vec3<double> fwd = normalized(Vec3<double>{across.z, 0.0, -across.x});  // up x across
  const Quat<float> q0 = qbetween(Vec3<float>{float(fwd.x), float(fwd.y), float(fwd.z)},
                                  Vec3<float>{0.f, 0.f, 1.f});
  for (int64_t i = 0; i < n; ++i) {
    Vec3<float> g = qrot(q0, Vec3<float>{float(pos[3 * i]), float(pos[3 * i + 1]),
                                         float(pos[3 * i + 2])});
    global[3 * i] = g.x;
    global[3 * i + 1] = g.y;
    global[3 * i + 2] = g.z;
  }
}

}  // namespace mg
