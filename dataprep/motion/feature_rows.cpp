// Foot contacts, local rotations, root channels, ric / vel (docs/motion-representation.md#extraction) and the
// concatenation of one feature row per frame step. All float32, as upstream.
#include <cassert>
#include <cmath>

#include "dataprep/motion/extraction_steps.h"
#include "dataprep/motion/feature_layout.h"
#include "dataprep/motion/quaternion.h"

namespace mg {
namespace {

inline Vec3<float> joint(const float* g, int j) { return {g[3 * j], g[3 * j + 1], g[3 * j + 2]}; }
inline Quat<float> quat(const float* q) { return {q[0], q[1], q[2], q[3]}; }
inline void store(float* dst, Vec3<float> v) { dst[0] = v.x; dst[1] = v.y; dst[2] = v.z; }

// Contact bit: squared per-frame displacement (summed in float32) below the threshold,
// compared in double as NumPy does against the float64 threshold array.
inline float contact(const float* g0, const float* g1, int j, double threshold) {
  float dx = g1[3 * j] - g0[3 * j], dy = g1[3 * j + 1] - g0[3 * j + 1],
        dz = g1[3 * j + 2] - g0[3 * j + 2];
  return double(dx * dx + dy * dy + dz * dz) < threshold ? 1.f : 0.f;
}

// qbetween(raw, d) for a rest direction raw = sign * e_axis (every raw of
// docs/motion-representation.md#skeletons is a signed unit axis). The general formula's products
// with the zero components of raw are exact zeros, so this gives the same floats while skipping
// them.
inline Quat<float> between_axis(int axis, float sign, Vec3<float> d) {
  Vec3<float> v;
  float dotp;
  if (axis == 0) {
    v = {0.f, -(sign * d.z), sign * d.y};
    dotp = sign * d.x;
  } else if (axis == 1) {
    v = {sign * d.z, 0.f, -(sign * d.x)};
    dotp = sign * d.y;
  } else {
    v = {-(sign * d.y), sign * d.x, 0.f};
    dotp = sign * d.z;
  }
  const float w = std::sqrt(squared_norm(d)) + dotp;
  const float n = std::sqrt(w * w + v.x * v.x + v.y * v.y + v.z * v.z);
  return {w / n, v.x / n, v.y / n, v.z / n};
}

}  // namespace

void local_rotations(const float* g, const float* r, const Skeleton& sk, float* loc) {
  const Quat<float> root = quat(r);
  for (int c = 0; c < 4; ++c) loc[c] = r[c];
  for (const auto& chain : sk.chains) {
    Quat<float> R = root;  // also for the chains that start at the spine / neck joint
    for (size_t i = 1; i < chain.size(); ++i) {
      const int a = chain[i - 1], b = chain[i];
      Vec3<float> d = joint(g, b) - joint(g, a);
      d = normalized(d);
      const auto& raw = sk.raw[b];
      const int axis = raw[0] != 0 ? 0 : raw[1] != 0 ? 1 : 2;
      Quat<float> qb = between_axis(axis, float(raw[axis]), d);
      Quat<float> l = qmul(qinv(R), qb);
      loc[4 * b] = l.w; loc[4 * b + 1] = l.x; loc[4 * b + 2] = l.y; loc[4 * b + 3] = l.z;
      R = qmul(R, l);
    }
  }
}

void assemble_rows(const float* global, const float* rot, int64_t frames, const Skeleton& sk,
                   float* out) {
  const int J = sk.joints;
  assert(J <= 64);
  const FeatureLayout L = FeatureLayout::for_joints(J);
  float loc[64 * 4];
  for (int64_t t = 0; t + 1 < frames; ++t) {
    const float* g0 = global + t * J * 3;
    const float* g1 = g0 + J * 3;
    const Quat<float> r0 = quat(rot + 4 * t), r1 = quat(rot + 4 * t + 4);
    float* row = out + t * L.dim;
    // Quirk (yaw wrap): no sign canonicalization of r[t+1] ⊗ r[t]*.
    row[0] = std::asin(qmul(r1, qinv(r0)).y);
    // Quirk: the root velocity uses r[t+1], the joint velocities r[t].
    Vec3<float> v = qrot(r1, joint(g1, 0) - joint(g0, 0));
    row[1] = v.x;
    row[2] = v.z;
    row[3] = g0[1];
    const Vec3<float> ground{g0[0], 0.f, g0[2]};
    for (int j = 1; j < J; ++j) {
      Vec3<float> p = joint(g0, j);
      store(row + L.ric_index(j, 0), qrot(r0, Vec3<float>{p.x - ground.x, p.y, p.z - ground.z}));
    }
    local_rotations(g0, rot + 4 * t, sk, loc);
    for (int j = 1; j < J; ++j) {
      const float* q = loc + 4 * j;
      matrix_to_six(quat_to_matrix(Quat<float>{q[0], q[1], q[2], q[3]}), row + L.rot_index(j, 0));
    }
    for (int j = 0; j < J; ++j)
      store(row + L.vel_index(j, 0), qrot(r0, joint(g1, j) - joint(g0, j)));
    float* c = row + L.contacts;
    c[0] = contact(g0, g1, sk.foot_left[0], sk.contact_threshold);
    c[1] = contact(g0, g1, sk.foot_left[1], sk.contact_threshold);
    c[2] = contact(g0, g1, sk.foot_right[0], sk.contact_threshold);
    c[3] = contact(g0, g1, sk.foot_right[1], sk.contact_threshold);
  }
}

}  // namespace mg
