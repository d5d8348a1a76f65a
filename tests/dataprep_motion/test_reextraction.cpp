// Re-extraction from new_joints (C-13 ... C-17, docs/motion-representation.md#checks). The input
// lacks the last source frame, so only the columns that do not depend on r near the end must agree
// on every row (C-14); all columns agree on rows whose smoothing window stays inside.
#include <gtest/gtest.h>

#include "dataprep/motion/extraction_steps.h"
#include "dataprep/motion/feature_layout.h"
#include "dataprep/motion/quaternion.h"
#include "dataprep/motion/recovery.h"
#include "tests/dataprep_motion/motion_fixtures.h"

namespace mg {
namespace {

using test::D, test::J;

// The 144 r-independent columns (docs/motion-representation.md#checks): dim 3, ric y, rot of joints
// 4-12 and 15-21, vel y, contacts.
std::vector<int> r_independent_columns() {
  const FeatureLayout L = FeatureLayout::for_joints(J);
  std::vector<int> c{3};
  for (int j = 1; j < J; ++j) c.push_back(L.ric_index(j, 1));
  for (int j = 1; j < J; ++j)
    if ((j >= 4 && j <= 12) || j >= 15)
      for (int k = 0; k < 6; ++k) c.push_back(L.rot_index(j, k));
  for (int j = 0; j < J; ++j) c.push_back(L.vel_index(j, 1));
  for (int k = 0; k < 4; ++k) c.push_back(L.contacts + k);
  return c;
}

TEST(Reextraction, C13_AllColumnsWhereTheWindowIsComplete) {
  MG_REQUIRE_FIXTURES();
  for (const auto& c : test::released_clips()) {
    auto f = test::extract(c.joints, c.rows);
    ASSERT_EQ(int64_t(f.size()), (c.rows - 1) * D);
    const int64_t t_src = c.rows + 1;
    EXPECT_LT(test::max_diff_cols(f, c.feats, D, 0, t_src - 82, test::all_columns(D)), 5e-5)
        << c.name;
  }
}

TEST(Reextraction, C14_RIndependentColumnsOnEveryRow) {
  MG_REQUIRE_FIXTURES();
  auto cols = r_independent_columns();
  ASSERT_EQ(cols.size(), 144u);
  for (const auto& c : test::released_clips()) {
    auto f = test::extract(c.joints, c.rows);
    EXPECT_LT(test::max_diff_cols(f, c.feats, D, 0, c.rows - 1, cols), 5e-5) << c.name;
    int mismatches = 0;
    for (int64_t t = 0; t + 1 < c.rows; ++t)
      for (int k = 259; k < 263; ++k) mismatches += f[t * D + k] != c.feats[t * D + k];
    EXPECT_EQ(mismatches, 0) << c.name;
  }
}

TEST(Reextraction, C15_RoundTripThroughRecovery) {
  MG_REQUIRE_FIXTURES();
  for (const auto& c : test::released_clips()) {
    auto f = test::extract(c.joints, c.rows);
    auto rec = recover_from_ric(f.data(), c.rows - 1, D);
    EXPECT_LT(test::max_abs_diff(rec.data(), c.joints.data(), (c.rows - 1) * J * 3), 1e-5)
        << c.name;
  }
}

TEST(Reextraction, C16_InvariantToYawTranslationAndScale) {
  MG_REQUIRE_FIXTURES();
  const Quat<double> q = qyaw(0.7);
  for (const auto& c : test::released_clips()) {
    std::vector<float> moved(c.joints.size());
    for (size_t i = 0; i < c.joints.size(); i += 3) {
      Vec3<double> v = qrot(q, Vec3<double>{c.joints[i], c.joints[i + 1], c.joints[i + 2]});
      moved[i] = float(1.37 * v.x + 3.2);
      moved[i + 1] = float(1.37 * v.y - 0.4);
      moved[i + 2] = float(1.37 * v.z - 1.1);
    }
    auto a = test::extract(c.joints, c.rows), b = test::extract(moved, c.rows);
    EXPECT_LT(test::max_abs_diff(a.data(), b.data(), int64_t(a.size())), 5e-5) << c.name;
  }
}

TEST(Reextraction, C17_RetargetingTheTargetFrameIsIdentity) {
  MG_REQUIRE_FIXTURES();
  const Skeleton& sk = humanml3d_skeleton();
  auto target = test::target_frame();
  auto off = target_offsets(sk, target);
  std::vector<double> out(target.size());
  retarget_skeleton(target.data(), 1, sk, off, out.data());
  for (size_t i = 0; i < target.size(); ++i) EXPECT_NEAR(out[i], target[i], 1e-12) << i;
  // The 9-decimal table of docs/motion-representation.md#humanml3d-skeleton is the same skeleton.
  const auto& table = humanml3d_target_offsets();
  for (int j = 0; j < J; ++j)
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(table[j][k], off[j][k], 1e-9) << j;
}

TEST(Reextraction, Float32AndFloat64InputsAgree) {
  MG_REQUIRE_FIXTURES();
  auto c = test::load_released("humanml3d", "012314");
  std::vector<double> d(c.joints.begin(), c.joints.end());
  const Skeleton& sk = humanml3d_skeleton();
  FeatureExtractor ex(sk, humanml3d_target_offsets());
  std::vector<float> a(size_t((c.rows - 1) * D)), b(a.size());
  ex.extract(c.joints.data(), int64_t(c.joints.size()), c.rows, a.data(), "f32");
  ex.extract(d.data(), int64_t(d.size()), c.rows, b.data(), "f64");
  EXPECT_EQ(a, b);  // float32 values are exact in double, so the paths are identical
}

}  // namespace
}  // namespace mg
