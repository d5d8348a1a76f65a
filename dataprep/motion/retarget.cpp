// "uniform skeleton" (docs/motion-representation.md#retargeting), closed form: each bone keeps its
// per-frame direction and gets the target length; the root is scaled about the world origin by a
// factor taken from frame 0's two scale bones. (Upstream does IK + FK; the root rotation cancels,
// so the result is this closed form up to float32 rounding.)
#include <cassert>
#include <cmath>

#include "dataprep/motion/extraction_steps.h"

namespace mg {
namespace {

template <class T>
double bone_length(const T* frame, int a, int b) {
  double dx = double(frame[3 * b]) - double(frame[3 * a]);
  double dy = double(frame[3 * b + 1]) - double(frame[3 * a + 1]);
  double dz = double(frame[3 * b + 2]) - double(frame[3 * a + 2]);
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace

template <class T>
void retarget_skeleton(const T* in, int64_t frames, const Skeleton& sk,
                       const std::vector<std::array<double, 3>>& offsets, double* out) {
  const int J = sk.joints;
  assert(J <= 64);  // the two skeletons have 21 and 22 joints
  double len[64];
  for (int j = 0; j < J; ++j)
    len[j] = std::sqrt(offsets[j][0] * offsets[j][0] + offsets[j][1] * offsets[j][1] +
                       offsets[j][2] * offsets[j][2]);
  const int a = sk.scale_joints[0], b = sk.scale_joints[1];
  // A zero source length gives inf here and NaN downstream; the caller reports it.
  const double scale = (len[a] + len[b]) / (bone_length(in, sk.parents[a], a) +
                                            bone_length(in, sk.parents[b], b));
  for (int64_t t = 0; t < frames; ++t) {
    const T* p = in + t * J * 3;
    double* q = out + t * J * 3;
    for (int c = 0; c < 3; ++c) q[c] = scale * double(p[c]);
    for (const auto& chain : sk.chains) {
      for (size_t i = 1; i < chain.size(); ++i) {
        const int pa = chain[i - 1], ch = chain[i];
        double d[3] = {double(p[3 * ch]) - double(p[3 * pa]),
                       double(p[3 * ch + 1]) - double(p[3 * pa + 1]),
                       double(p[3 * ch + 2]) - double(p[3 * pa + 2])};
        const double k = len[ch] / std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (int c = 0; c < 3; ++c) q[3 * ch + c] = q[3 * pa + c] + k * d[c];
      }
    }
  }
}

template void retarget_skeleton<float>(const float*, int64_t, const Skeleton&,
                                        const std::vector<std::array<double, 3>>&, double*);
template void retarget_skeleton<double>(const double*, int64_t, const Skeleton&,
                                         const std::vector<std::array<double, 3>>&, double*);

}  // namespace mg
