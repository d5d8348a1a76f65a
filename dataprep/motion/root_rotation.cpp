// Root rotation r[t] (docs/motion-representation.md#root-rotation) from the across vector (hip-sign
// quirk), forward smoothed over time with SciPy's gaussian_filter1d(sigma=20, mode="nearest") in
// float64, then between(fwd, +Z) in float32, and r[0] forced to the identity (quirk).
#include <algorithm>
#include <cmath>

#include "dataprep/motion/extraction_steps.h"
#include "dataprep/motion/quaternion.h"

namespace mg {
namespace {

constexpr int kRadius = 80;            // int(4 * sigma + 0.5), sigma = 20
constexpr int kTaps = 2 * kRadius + 1;

// out[t] = sum_i w[i] * x[clamp(t + i - 80, 0, T - 1)], through a padded copy so the
// inner loop runs over t without branches (and vectorizes).
void gaussian_nearest(const double* x, int64_t frames, double* pad, double* out) {
  for (int64_t i = 0; i < frames + 2 * kRadius; ++i)
    pad[i] = x[std::clamp<int64_t>(i - kRadius, 0, frames - 1)];
  const auto& w = gaussian_weights();
  std::fill(out, out + frames, 0.0);
  for (int i = 0; i < kTaps; ++i) {
    const double wi = w[i];
    const double* src = pad + i;
    for (int64_t t = 0; t < frames; ++t) out[t] += wi * src[t];
  }
}

}  // namespace

const std::array<double, 161>& gaussian_weights() {
  static const std::array<double, kTaps> w = [] {
    std::array<double, kTaps> v{};
    double sum = 0;
    for (int k = -kRadius; k <= kRadius; ++k) {
      v[k + kRadius] = std::exp(-0.5 / 400.0 * double(k) * double(k));
      sum += v[k + kRadius];
    }
    for (double& x : v) x /= sum;
    return v;
  }();
  return w;
}

void root_rotations(const float* global, int64_t frames, const Skeleton& sk, float* rot,
                    std::vector<double>& scratch, const RootRotationOptions& opts) {
  const int J = sk.joints;
  const int64_t T = frames;
  if (scratch.size() < size_t(4 * T + 2 * kRadius)) scratch.resize(size_t(4 * T + 2 * kRadius));
  double* fx = scratch.data();          // (T) forward x, then smoothed
  double* fz = fx + T;                  // (T) forward z
  double* pad = fz + T;                 // (T + 160) padded input
  double* out = pad + T + 2 * kRadius;  // (T) filter output
  const auto& f = sk.face_joints;       // (r_hip, l_hip, r_sh, l_sh) slots
  const float hip = opts.hip_sign_quirk ? -1.f : 1.f;
  for (int64_t t = 0; t < T; ++t) {
    const float* g = global + t * J * 3;
    float a[3];
    for (int c = 0; c < 3; ++c)
      a[c] = hip * (g[3 * f[0] + c] - g[3 * f[1] + c]) + (g[3 * f[2] + c] - g[3 * f[3] + c]);
    const float n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    fx[t] = double(a[2] / n);   // (0, 1, 0) x across = (across.z, 0, -across.x)
    fz[t] = -double(a[0] / n);
  }
  if (opts.smooth) {
    gaussian_nearest(fx, T, pad, out);
    std::copy(out, out + T, fx);
    gaussian_nearest(fz, T, pad, out);
    std::copy(out, out + T, fz);
  }
  for (int64_t t = 0; t < T; ++t) {
    const double n = std::sqrt(fx[t] * fx[t] + fz[t] * fz[t]);
    Quat<float> q = qbetween(Vec3<float>{float(fx[t] / n), 0.f, float(fz[t] / n)},
                             Vec3<float>{0.f, 0.f, 1.f});
    float* r = rot + 4 * t;
    r[0] = q.w; r[1] = q.x; r[2] = q.y; r[3] = q.z;
  }
  if (opts.identity_first) {
    rot[0] = 1.f; rot[1] = 0.f; rot[2] = 0.f; rot[3] = 0.f;
  }
}

}  // namespace mg
