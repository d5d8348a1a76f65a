#pragma once
// Quaternion and rotation helpers (docs/motion-representation.md#quaternions-and-rotations),
// header-only so the extraction loops inline them. Quaternions are (w, x, y, z), Hamilton product;
// the templates run in float (the upstream float32 path) or double. No function
// renormalizes except between(), exactly as upstream.
#include <cmath>

namespace mg {

template <class T>
struct Vec3 {
  T x, y, z;
};

template <class T>
struct Quat {
  T w, x, y, z;
};

// Row-major 3x3: m[row][col].
template <class T>
struct Mat3 {
  T m[3][3];
};

template <class T> inline Vec3<T> operator+(Vec3<T> a, Vec3<T> b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class T> inline Vec3<T> operator-(Vec3<T> a, Vec3<T> b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class T> inline Vec3<T> operator*(T s, Vec3<T> a) { return {s * a.x, s * a.y, s * a.z}; }
template <class T> inline T dot(Vec3<T> a, Vec3<T> b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class T> inline Vec3<T> cross(Vec3<T> a, Vec3<T> b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
// (x² + y²) + z², the order of a NumPy/torch sum over the last axis of length 3.
template <class T> inline T squared_norm(Vec3<T> a) { return a.x * a.x + a.y * a.y + a.z * a.z; }
template <class T> inline Vec3<T> normalized(Vec3<T> a) {
  T n = std::sqrt(squared_norm(a));
  return {a.x / n, a.y / n, a.z / n};
}

// Hamilton product q ⊗ r: rot(q ⊗ r, v) = rot(q, rot(r, v)).
template <class T>
inline Quat<T> qmul(Quat<T> q, Quat<T> r) {
  return {q.w * r.w - q.x * r.x - q.y * r.y - q.z * r.z,
          q.w * r.x + q.x * r.w + q.y * r.z - q.z * r.y,
          q.w * r.y - q.x * r.z + q.y * r.w + q.z * r.x,
          q.w * r.z + q.x * r.y - q.y * r.x + q.z * r.w};
}

// Conjugate; the inverse of a unit quaternion.
template <class T>
inline Quat<T> qinv(Quat<T> q) { return {q.w, -q.x, -q.y, -q.z}; }

// rot(q, v) = v + 2·(w·(u × v) + u × (u × v)). Leaves y bit-exact for a pure yaw.
template <class T>
inline Vec3<T> qrot(Quat<T> q, Vec3<T> v) {
  Vec3<T> u{q.x, q.y, q.z};
  Vec3<T> uv = cross(u, v);
  Vec3<T> uuv = cross(u, uv);
  return {v.x + 2 * (q.w * uv.x + uuv.x), v.y + 2 * (q.w * uv.y + uuv.y),
          v.z + 2 * (q.w * uv.z + uuv.z)};
}

// Minimal-arc rotation taking the direction of a onto that of b:
// normalize([√(|a|²|b|²) + a·b, a × b]). NaN for antiparallel or zero inputs (as upstream).
template <class T>
inline Quat<T> qbetween(Vec3<T> a, Vec3<T> b) {
  Vec3<T> v = cross(a, b);
  T w = std::sqrt(squared_norm(a) * squared_norm(b)) + dot(a, b);
  T n = std::sqrt(w * w + v.x * v.x + v.y * v.y + v.z * v.z);
  return {w / n, v.x / n, v.y / n, v.z / n};
}

// Qy(θ) = (cos θ/2, 0, sin θ/2, 0): a rotation by θ about +Y (adds θ to a heading).
template <class T>
inline Quat<T> qyaw(T theta) {
  return {std::cos(theta / 2), 0, std::sin(theta / 2), 0};
}

// Active rotation matrix of q (any norm: s = 2/|q|²), M·v = rot(q, v).
template <class T>
inline Mat3<T> quat_to_matrix(Quat<T> q) {
  T r = q.w, i = q.x, j = q.y, k = q.z;
  T s = T(2) / (r * r + i * i + j * j + k * k);
  return {{{1 - s * (j * j + k * k), s * (i * j - k * r), s * (i * k + j * r)},
           {s * (i * j + k * r), 1 - s * (i * i + k * k), s * (j * k - i * r)},
           {s * (i * k - j * r), s * (j * k + i * r), 1 - s * (i * i + j * j)}}};
}

// 6-D value: the first two columns, column 0 first (M00, M10, M20, M01, M11, M21).
template <class T>
inline void matrix_to_six(const Mat3<T>& m, T* six) {
  six[0] = m.m[0][0]; six[1] = m.m[1][0]; six[2] = m.m[2][0];
  six[3] = m.m[0][1]; six[4] = m.m[1][1]; six[5] = m.m[2][1];
}

// Gram–Schmidt by cross products: x = a/|a|, z = (x × b)/|x × b|, y = z × x; columns x|y|z.
template <class T>
inline Mat3<T> six_to_matrix(const T* six) {
  Vec3<T> x = normalized(Vec3<T>{six[0], six[1], six[2]});
  Vec3<T> z = normalized(cross(x, Vec3<T>{six[3], six[4], six[5]}));
  Vec3<T> y = cross(z, x);
  return {{{x.x, y.x, z.x}, {x.y, y.y, z.y}, {x.z, y.z, z.z}}};
}

template <class T>
inline Mat3<T> matmul(const Mat3<T>& a, const Mat3<T>& b) {
  Mat3<T> c;
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col)
      c.m[r][col] = a.m[r][0] * b.m[0][col] + a.m[r][1] * b.m[1][col] + a.m[r][2] * b.m[2][col];
  return c;
}

template <class T>
inline Vec3<T> matvec(const Mat3<T>& a, Vec3<T> v) {
  return {a.m[0][0] * v.x + a.m[0][1] * v.y + a.m[0][2] * v.z,
          a.m[1][0] * v.x + a.m[1][1] * v.y + a.m[1][2] * v.z,
          a.m[2][0] * v.x + a.m[2][1] * v.y + a.m[2][2] * v.z};
}

}  // namespace mg
