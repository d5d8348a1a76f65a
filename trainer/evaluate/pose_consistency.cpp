#include "trainer/evaluate/pose_consistency.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace mg {
namespace {

void check(const FeatureSeq& gen, const FeatureSeq& gt) {
  if (gen.frames < 4 || gt.frames < 4)
    throw bad_input("pose consistency needs motions of at least 4 frames (one code)");
  if (gen.dim != gt.dim) throw bad_input("pose consistency: feature dims differ");
}

// |a_f - b_g| over dims.
double frame_distance(const FeatureSeq& a, int64_t f, const FeatureSeq& b, int64_t g) {
  double s = 0;
  const float* pa = a.data + f * a.dim;
  const float* pb = b.data + g * b.dim;
  for (int d = 0; d < a.dim; ++d) s += double(pa[d] - pb[d]) * double(pa[d] - pb[d]);
  return std::sqrt(s);
}

// |v_a(f) - v_b(g)| with the velocity rule of the header.
double velocity_distance(const FeatureSeq& a, int64_t f, const FeatureSeq& b, int64_t g) {
  const int64_t fa = f + 1 < a.frames ? f : a.frames - 2;
  const int64_t gb = g + 1 < b.frames ? g : b.frames - 2;
  double s = 0;
  for (int d = 0; d < a.dim; ++d) {
    const double va = double(a.data[(fa + 1) * a.dim + d]) - a.data[fa * a.dim + d];
    const double vb = double(b.data[(gb + 1) * b.dim + d]) - b.data[gb * b.dim + d];
    s += (va - vb) * (va - vb);
  }
  return std::sqrt(s);
}

PoseError window(const FeatureSeq& gen, int64_t s, const FeatureSeq& gt, int64_t g) {
  PoseError e;
  for (int u = 0; u < 4; ++u) {
    e.recon += frame_distance(gen, s + u, gt, g + u) / 4;
    e.vel += velocity_distance(gen, s + u, gt, g + u) / 4;
  }
  return e;
}

}  // namespace

PoseError initial_pose_error(const FeatureSeq& gen, const FeatureSeq& gt) {
  check(gen, gt);
  return window(gen, 0, gt, 0);
}

namespace {

// The mean over ground-truth windows [begin, end) of R(4j', 4j), j' = min(j, the
// generated motion's last window).
PoseError aligned_windows(const FeatureSeq& gen, const FeatureSeq& gt, int64_t begin, int64_t end) {
  const int64_t last = gen.frames / 4 - 1;
  PoseError total;
  for (int64_t j = begin; j < end; ++j) {
    const PoseError e = window(gen, 4 * std::min(j, last), gt, 4 * j);
    total.recon += e.recon / double(end - begin);
    total.vel += e.vel / double(end - begin);
  }
  return total;
}

}  // namespace

PoseError prefix_pose_error(const FeatureSeq& gen, const FeatureSeq& gt, int64_t codes) {
  check(gen, gt);
  if (codes < 1 || 4 * codes > gt.frames) throw bad_input("prefix pose error: the prefix is outside the motion");
  return aligned_windows(gen, gt, 0, codes);
}

PoseError continuation_pose_error(const FeatureSeq& gen, const FeatureSeq& gt, int64_t codes) {
  check(gen, gt);
  const int64_t windows = gt.frames / 4;
  if (codes < 1 || codes > windows) throw bad_input("continuation pose error: the prefix is outside the motion");
  return aligned_windows(gen, gt, std::min(codes, windows - 1), windows);
}

PoseError last_pose_error(const FeatureSeq& gen, const FeatureSeq& gt) {
  check(gen, gt);
  return window(gen, gen.frames - 4, gt, gt.frames - 4);
}

PoseError key_pose_error(const FeatureSeq& gen, const FeatureSeq& gt,
                         const std::vector<int64_t>& key_codes) {
  check(gen, gt);
  if (key_codes.empty()) throw bad_input("key pose error needs at least one key");
  PoseError total;
  const int64_t windows = gen.frames / 4;
  for (int64_t j : key_codes) {
    const int64_t g = 4 * j;
    if (j < 0 || g + 4 > gt.frames) throw bad_input("key code index outside the motion");
    PoseError best;
    double best_r = std::numeric_limits<double>::infinity();
    for (int64_t m = 0; m < windows; ++m) {
      PoseError e = window(gen, 4 * m, gt, g);
      if (e.recon < best_r) { best_r = e.recon; best = e; }
    }
    total.recon += best.recon / double(key_codes.size());
    total.vel += best.vel / double(key_codes.size());
  }
  return total;
}

PoseError inbetween_pose_error(const FeatureSeq& gen, const FeatureSeq& gt) {
  PoseError a = initial_pose_error(gen, gt), b = last_pose_error(gen, gt);
  return {(a.recon + b.recon) / 2, (a.vel + b.vel) / 2};
}

}  // namespace mg
