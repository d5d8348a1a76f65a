// Rodrigues and the forward kinematics of kinematics.h.
#include "dataprep/amass/kinematics.h"

#include <cmath>

namespace mg {

void rodrigues(const double v[3], double R[9]) {
  const double t = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (t < 1e-12) {
    for (int i = 0; i < 9; ++i) R[i] = i % 4 == 0 ? 1.0 : 0.0;
    return;
  }
  const double x = v[0] / t, y = v[1] / t, z = v[2] / t;
  const double s = std::sin(t), c = std::cos(t), u = 1 - c;
  R[0] = c + u * x * x;     R[1] = u * x * y - s * z; R[2] = u * x * z + s * y;
  R[3] = u * x * y + s * z; R[4] = c + u * y * y;     R[5] = u * y * z - s * x;
  R[6] = u * x * z - s * y; R[7] = u * y * z + s * x; R[8] = c + u * z * z;
}

void posed_joint_positions(const int* parents, int joints, const double* rest,
                           const double* axis_angles, double* out, double* global) {
  // A leaf's global rotation is computed too: it costs less than knowing the leaves.
  for (int j = 0; j < joints; ++j) {
    double local[9];
    rodrigues(axis_angles + 3 * j, local);
    double* G = &global[size_t(j) * 9];
    double* p = out + 3 * j;
    const int q = parents[j];
    if (q < 0) {
      for (int i = 0; i < 9; ++i) G[i] = local[i];
      for (int k = 0; k < 3; ++k) p[k] = rest[3 * j + k];
      continue;
    }
    const double* P = &global[size_t(q) * 9];
    const double d[3] = {rest[3 * j] - rest[3 * q], rest[3 * j + 1] - rest[3 * q + 1],
                         rest[3 * j + 2] - rest[3 * q + 2]};
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c)
        G[3 * r + c] = P[3 * r] * local[c] + P[3 * r + 1] * local[3 + c] + P[3 * r + 2] * local[6 + c];
      p[r] = out[3 * q + r] + P[3 * r] * d[0] + P[3 * r + 1] * d[1] + P[3 * r + 2] * d[2];
    }
  }
}

}  // namespace mg
