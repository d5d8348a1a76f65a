// The extraction pipeline (docs/motion-representation.md#extraction): retarget ->
// floor/origin/facing -> root rotations -> rows. Input checks up front; NaN that upstream would
// write for a degenerate pose is turned into an error naming the clip and the first frame affected.
#include "dataprep/motion/features.h"

#include <cmath>
#include <cstring>

#include "core/error.h"
#include "dataprep/motion/extraction_steps.h"
#include "dataprep/motion/feature_layout.h"

namespace mg {
namespace {

// True if no value of v[0, n) is NaN or Inf: an exponent of all ones. Branch-free bit
// test OR-reduced over the block, so the compiler can vectorize it.
inline bool all_finite(const float* v, int64_t n) {
  uint32_t bad = 0;
  for (int64_t i = 0; i < n; ++i) {
    uint32_t b;
    std::memcpy(&b, v + i, 4);
    bad |= uint32_t((b & 0x7f800000u) == 0x7f800000u);
  }
  return bad == 0;
}
inline bool all_finite(const double* v, int64_t n) {
  uint64_t bad = 0;
  for (int64_t i = 0; i < n; ++i) {
    uint64_t b;
    std::memcpy(&b, v + i, 8);
    bad |= uint64_t((b & 0x7ff0000000000000ull) == 0x7ff0000000000000ull);
  }
  return bad == 0;
}

// First block i in [0, n) of `width` values starting every `stride` values (offset
// `first`) that holds a NaN or Inf, or -1.
template <class T>
int64_t first_nonfinite(const T* v, int64_t n, int64_t stride, int64_t first = 0,
                        int64_t width = -1) {
  if (width < 0) width = stride;
  for (int64_t i = 0; i < n; ++i)
    if (!all_finite(v + i * stride + first, width)) return i;
  return -1;
}

template <class T>
void check_input(const T* joints, int64_t values, int64_t frames, const Skeleton& sk,
                 const std::string& id) {
  if (frames < 2)
    throw bad_input("clip " + id + ": " + std::to_string(frames) +
                    " frames; feature extraction needs at least 2 (T frames give T-1 rows)");
  const int64_t per_frame = int64_t(sk.joints) * 3;
  if (values != frames * per_frame) {
    std::string got = values % (frames * 3) == 0
                          ? std::to_string(values / (frames * 3)) + " joints per frame"
                          : std::to_string(values) + " values";
    throw bad_input("clip " + id + ": wrong joint count for skeleton " + sk.name + ": got " +
                    got + ", expected " + std::to_string(sk.joints) + " joints x 3 for " +
                    std::to_string(frames) + " frames");
  }
  int64_t bad = first_nonfinite(joints, frames, per_frame);
  if (bad >= 0)
    throw bad_input("clip " + id + ": frame " + std::to_string(bad) +
                    " has a NaN or Inf joint coordinate");
}

// Grow-only: resize() after a shrink would value-initialize (memset) the regrown part.
template <class V>
void ensure_size(V& v, size_t n) {
  if (v.size() < n) v.resize(n);
}

Error degenerate(const std::string& id, int64_t frame, const std::string& what) {
  return bad_input("clip " + id + ": degenerate pose at frame " + std::to_string(frame) + ": " +
                   what + " (the upstream extractor would write NaN here)");
}

}  // namespace

FeatureExtractor::FeatureExtractor(const Skeleton& sk,
                                   const std::vector<std::array<double, 3>>& offsets)
    : sk_(sk), offsets_(offsets) {
  if (int(offsets.size()) != sk.joints)
    throw bad_input("target offsets have " + std::to_string(offsets.size()) +
                    " joints, skeleton " + sk.name + " has " + std::to_string(sk.joints));
}

template <class T>
void FeatureExtractor::run(const T* joints, int64_t values, int64_t frames, float* out,
                           const std::string& id) {
  check_input(joints, values, frames, sk_, id);
  const int64_t per_frame = int64_t(sk_.joints) * 3;
  ensure_size(pos_, size_t(frames * per_frame));
  ensure_size(global_, size_t(frames * per_frame));
  ensure_size(root_rot_, size_t(frames * 4));
  retarget_skeleton(joints, frames, sk_, offsets_, pos_.data());
  canonicalize(pos_.data(), frames, sk_, global_.data());
  int64_t bad = first_nonfinite(global_.data(), frames, per_frame);
  if (bad >= 0)
    throw degenerate(id, bad, "a bone has zero length, or the initial facing (frame 0 hips and "
                              "shoulders) is undefined");
  root_rotations(global_.data(), frames, sk_, root_rot_.data(), smooth_);
  bad = first_nonfinite(root_rot_.data(), frames, 4);
  if (bad >= 0)
    throw degenerate(id, bad, "the facing direction from hips and shoulders is undefined");
  assemble_rows(global_.data(), root_rot_.data(), frames, sk_, out);
  // Given finite G and r, only between() of the local rotations (rot group) and asin() of a heading step
  // of about 180 degrees in one frame (dim 0) can still produce NaN.
  const FeatureLayout L = FeatureLayout::for_joints(sk_.joints);
  bad = first_nonfinite(out, frames - 1, L.dim, L.rot, L.vel - L.rot);
  if (bad >= 0)
    throw degenerate(id, bad, "a bone points exactly opposite its rest direction");
  bad = first_nonfinite(out, frames - 1, L.dim, 0, 1);
  if (bad >= 0) throw degenerate(id, bad, "the heading turns by about 180 degrees in one frame");
}

void FeatureExtractor::extract(const double* joints, int64_t values, int64_t frames, float* out,
                               const std::string& clip_id) {
  run(joints, values, frames, out, clip_id);
}

void FeatureExtractor::extract(const float* joints, int64_t values, int64_t frames, float* out,
                               const std::string& clip_id) {
  run(joints, values, frames, out, clip_id);
}

ExtractedMotion extract_features(const std::vector<double>& joints, int64_t frames,
                                 const Skeleton& sk,
                                 const std::vector<std::array<double, 3>>& offsets,
                                 const std::string& clip_id) {
  FeatureExtractor ex(sk, offsets);
  ExtractedMotion m;
  m.rows = frames >= 2 ? frames - 1 : 0;
  m.dim = sk.feature_dim;
  m.features.resize(size_t(m.rows * m.dim));
  ex.extract(joints.data(), int64_t(joints.size()), frames, m.features.data(), clip_id);
  return m;
}

}  // namespace mg
