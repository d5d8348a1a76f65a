#pragma once
// A synthetic test motion on any skeleton: the rest pose of `offsets` (forward kinematics
// along the raw directions), wiggled per joint, yawed by psi0 + omega * t and walked
// forward. Smooth, non-degenerate, with a known heading rate.
#include <cmath>
#include <cstdint>
#include <vector>

#include "dataprep/motion/quaternion.h"
#include "dataprep/motion/skeleton.h"

namespace mg::test {

inline std::vector<double> synthetic_motion(const Skeleton& sk,
                                            const std::vector<std::array<double, 3>>& offsets,
                                            int64_t frames, double omega, double psi0 = 0.3,
                                            double scale = 1.0) {
  const int J = sk.joints;
  std::vector<double> rest(size_t(J) * 3, 0.0);
  rest[1] = 1.0 * scale;  // root height
  for (const auto& chain : sk.chains)
    for (size_t i = 1; i < chain.size(); ++i)
      for (int c = 0; c < 3; ++c)
        rest[3 * chain[i] + c] = rest[3 * chain[i - 1] + c] + offsets[chain[i]][c];
  std::vector<double> out(size_t(frames) * J * 3);
  for (int64_t t = 0; t < frames; ++t) {
    const Quat<double> q = qyaw(psi0 + omega * double(t));
    for (int j = 0; j < J; ++j) {
      Vec3<double> p{rest[3 * j], rest[3 * j + 1], rest[3 * j + 2]};
      const double w = 0.03 * scale;
      p = p + Vec3<double>{w * std::sin(0.21 * t + j), w * std::sin(0.17 * t + 2.0 * j),
                           w * std::cos(0.13 * t + 0.5 * j)};
      Vec3<double> g = qrot(q, p);
      double* o = &out[size_t((t * J + j) * 3)];
      o[0] = g.x + 0.01 * scale * double(t);
      o[1] = g.y;
      o[2] = g.z + 0.02 * scale * double(t);
    }
  }
  return out;
}

}  // namespace mg::test
