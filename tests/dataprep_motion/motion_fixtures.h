#pragma once
// Helpers of the motion tests: the fixture clips of docs/motion-representation.md#checks and
// the comparisons the checks are phrased in (largest absolute difference).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "dataprep/motion/features.h"
#include "dataprep/motion/quaternion.h"
#include "dataprep/motion/skeleton.h"
#include "dataprep/npy/npy.h"
#include "tests/common/test_env.h"

namespace mg::test {

// HumanML3D's sizes: 263 feature columns, 22 joints.
constexpr int D = 263, J = 22;

// Joint j of frame t of joints (frames, J, 3).
inline Vec3<float> jt(const std::vector<float>& joints, int64_t t, int j) {
  const float* p = &joints[size_t((t * J + j) * 3)];
  return {p[0], p[1], p[2]};
}

// One released clip: features (R, 263) and new_joints (R, 22, 3), both float32.
struct ReleasedClip {
  std::string name;
  int64_t rows = 0;            // R
  std::vector<float> feats;    // (R, 263)
  std::vector<float> joints;   // (R, 22, 3)
};

inline ReleasedClip load_released(const std::string& dir, const std::string& id) {
  ReleasedClip c;
  c.name = dir + "/" + id;
  std::vector<int64_t> fs, js;
  c.feats = read_npy_f32(fixture(dir + "/new_joint_vecs/" + id + ".npy"), &fs);
  c.joints = read_npy_f32(fixture(dir + "/new_joints/" + id + ".npy"), &js);
  c.rows = fs.at(0);
  return c;
}

// The two clips with both files: 012314 (current release) and 000000 (early 2022, <f8).
inline std::vector<ReleasedClip> released_clips() {
  return {load_released("humanml3d", "012314"), load_released("humanml3d_early_2022", "000000")};
}

// Rows 22 x 3 of the HumanML3D target frame (clip 000021 frame 0, first 22 of 52 joints).
inline std::vector<double> target_frame() {
  NpyArray a = read_npy(fixture("skeleton/000021_frame0_smplh52_joints.npy"));
  return std::vector<double>(a.data.begin(), a.data.begin() + 66);
}

// Re-extraction (docs/motion-representation.md#checks, C-13 ... C-17): joints (frames, 22, 3)
// through the whole extraction.
inline std::vector<float> extract(const std::vector<float>& joints, int64_t frames,
                                  const std::vector<std::array<double, 3>>& offsets =
                                      humanml3d_target_offsets()) {
  std::vector<double> j(joints.begin(), joints.end());
  return extract_features(j, frames, humanml3d_skeleton(), offsets, "test").features;
}

inline double max_abs_diff(const float* a, const float* b, int64_t n) {
  double m = 0;
  for (int64_t i = 0; i < n; ++i) m = std::max(m, std::abs(double(a[i]) - double(b[i])));
  return m;
}

// Largest |a - b| over rows [r0, r1) and the given columns of two (rows, dim) arrays.
inline double max_diff_cols(const std::vector<float>& a, const std::vector<float>& b, int dim,
                            int64_t r0, int64_t r1, const std::vector<int>& cols) {
  double m = 0;
  for (int64_t r = r0; r < r1; ++r)
    for (int c : cols) m = std::max(m, std::abs(double(a[r * dim + c]) - double(b[r * dim + c])));
  return m;
}

inline std::vector<int> all_columns(int dim) {
  std::vector<int> c(dim);
  for (int i = 0; i < dim; ++i) c[i] = i;
  return c;
}

}  // namespace mg::test
