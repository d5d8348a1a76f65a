#pragma once
// Small 3x3 rotation algebra for forward kinematics and BVH channels (header-only).
// Mat3 is row-major; rotations act on column vectors: v' = M v. Angles in radians.
#include <array>
#include <cmath>

namespace mg::rot3 {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;  // (3, 3) row-major

inline Mat3 identity() { return {1, 0, 0, 0, 1, 0, 0, 0, 1}; }

inline Mat3 mul(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      c[i * 3 + j] = a[i * 3] * b[j] + a[i * 3 + 1] * b[3 + j] + a[i * 3 + 2] * b[6 + j];
  return c;
}

inline Vec3 apply(const Mat3& m, const Vec3& v) {
  return {m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
          m[6] * v[0] + m[7] * v[1] + m[8] * v[2]};
}

inline Mat3 transpose(const Mat3& m) {
  return {m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]};
}

// Rotation by `angle` about coordinate axis 0 (X), 1 (Y) or 2 (Z).
inline Mat3 axis_rotation(int axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  switch (axis) {
    case 0: return {1, 0, 0, 0, c, -s, 0, s, c};
    case 1: return {c, 0, s, 0, 1, 0, -s, 0, c};
    default: return {c, -s, 0, s, c, 0, 0, 0, 1};
  }
}

inline Vec3 add(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3 scale(const Vec3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }
inline Vec3 normalized(const Vec3& a) { return scale(a, 1.0 / norm(a)); }

// Rotation about the unit axis `u` by `angle` (Rodrigues).
inline Mat3 axis_angle(const Vec3& u, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  const double x = u[0], y = u[1], z = u[2];
  return {t * x * x + c,     t * x * y - s * z, t * x * z + s * y,
          t * x * y + s * z, t * y * y + c,     t * y * z - s * x,
          t * x * z - s * y, t * y * z + s * x, t * z * z + c};
}

// Minimal-arc ("swing") rotation taking direction a onto direction b (qbetween of
// docs/motion-representation.md#quaternions-and-rotations, as a matrix). For antiparallel
// a, b any half turn about an axis orthogonal to a is minimal; we pick one deterministically
// instead of returning NaN.
inline Mat3 between(const Vec3& a, const Vec3& b) {
  const Vec3 ua = normalized(a), ub = normalized(b);
  const Vec3 axis = cross(ua, ub);
  const double s = norm(axis), c = dot(ua, ub);
  if (s < 1e-12) {
    if (c > 0) return identity();
    const Vec3 helper = std::fabs(ua[0]) < 0.9 ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
    return axis_angle(normalized(cross(ua, helper)), M_PI);
  }
  return axis_angle(scale(axis, 1.0 / s), std::atan2(s, c));
}

// The rotation whose columns are the orthonormal frame (x, y, z).
inline Mat3 from_columns(const Vec3& x, const Vec3& y, const Vec3& z) {
  return {x[0], y[0], z[0], x[1], y[1], z[1], x[2], y[2], z[2]};
}

}  // namespace mg::rot3
