// Recovery (docs/motion-representation.md#recovery): root integration, recover_from_ric,
// recover_from_rot (float32 like upstream).
#include "dataprep/motion/recovery.h"

#include <cmath>
#include <string>

#include "core/error.h"
#include "dataprep/motion/feature_layout.h"
#include "dataprep/motion/quaternion.h"

namespace mg {

RecoveredRoot recover_root(const float* f, int64_t rows, int dim) {
  RecoveredRoot r;
  r.quat.resize(size_t(rows * 4));
  r.pos.resize(size_t(rows * 3));
  double angle = 0, px = 0, pz = 0;  // running sums (torch.cumsum accumulates in double)
  for (int64_t t = 0; t < rows; ++t) {
    const float* d = f + t * dim;
    if (t > 0) angle += double(f[(t - 1) * dim]);
    const float a = float(angle);
    const Quat<float> q{std::cos(a), 0.f, std::sin(a), 0.f};
    if (t > 0) {
      const float* prev = f + (t - 1) * dim;
      Vec3<float> v = qrot(qinv(q), Vec3<float>{prev[1], 0.f, prev[2]});
      px += double(v.x);
      pz += double(v.z);
    }
    r.quat[4 * t] = q.w; r.quat[4 * t + 1] = q.x; r.quat[4 * t + 2] = q.y; r.quat[4 * t + 3] = q.z;
    r.pos[3 * t] = float(px);
    r.pos[3 * t + 1] = d[3];
    r.pos[3 * t + 2] = float(pz);
  }
  return r;
}

std::vector<float> recover_from_ric(const float* f, int64_t rows, int dim) {
  const FeatureLayout L = FeatureLayout::for_dim(dim);
  const int J = L.joints;
  RecoveredRoot root = recover_root(f, rows, dim);
  std::vector<float> out(size_t(rows * J * 3));
  for (int64_t t = 0; t < rows; ++t) {
    const float* q = &root.quat[4 * t];
    const float* p = &root.pos[3 * t];
    const Quat<float> qi = qinv(Quat<float>{q[0], q[1], q[2], q[3]});
    float* o = &out[size_t(t * J * 3)];
    o[0] = p[0]; o[1] = p[1]; o[2] = p[2];
    for (int j = 1; j < J; ++j) {
      const float* c = f + t * dim + L.ric_index(j, 0);
      Vec3<float> v = qrot(qi, Vec3<float>{c[0], c[1], c[2]});
      o[3 * j] = v.x + p[0];
      o[3 * j + 1] = v.y;
      o[3 * j + 2] = v.z + p[2];
    }
  }
  return out;
}

std::vector<float> recover_from_rot(const float* f, int64_t rows, int dim, const Skeleton& sk,
                                    const std::vector<std::array<double, 3>>& offsets) {
  const FeatureLayout L = FeatureLayout::for_dim(dim);
  if (L.joints != sk.joints || int(offsets.size()) != sk.joints)
    throw bad_input("recover_from_rot: " + std::to_string(dim) + "-wide features and " +
                    std::to_string(offsets.size()) + " offsets do not fit skeleton " + sk.name);
  const int J = sk.joints;
  RecoveredRoot root = recover_root(f, rows, dim);
  std::vector<float> out(size_t(rows * J * 3));
  for (int64_t t = 0; t < rows; ++t) {
    const float* q = &root.quat[4 * t];
    // M_root = mat(q[t]) itself, not its inverse (docs/motion-representation.md#recover_from_rot;
    // consistent with the local rotations).
    const Mat3<float> root_m = quat_to_matrix(Quat<float>{q[0], q[1], q[2], q[3]});
    float* o = &out[size_t(t * J * 3)];
    for (int c = 0; c < 3; ++c) o[c] = root.pos[3 * t + c];
    for (const auto& chain : sk.chains) {
      Mat3<float> m = root_m;
      for (size_t i = 1; i < chain.size(); ++i) {
        const int a = chain[i - 1], b = chain[i];
        m = matmul(m, six_to_matrix(f + t * dim + L.rot_index(b, 0)));
        const auto& off = offsets[b];
        Vec3<float> v = matvec(m, Vec3<float>{float(off[0]), float(off[1]), float(off[2])});
        o[3 * b] = v.x + o[3 * a];
        o[3 * b + 1] = v.y + o[3 * a + 1];
        o[3 * b + 2] = v.z + o[3 * a + 2];
      }
    }
  }
  return out;
}

}  // namespace mg
