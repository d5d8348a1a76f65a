// The yaw-wrap fixture momask/000612.npy (C-18, docs/motion-representation.md#checks; R = 199,
// float64), whose row 142 holds a negated half-step (docs/motion-representation.md#root-channels)
// that recovery then carries as a heading error (#yaw-wrap-and-recovery).
#include <gtest/gtest.h>

#include "dataprep/motion/extraction_steps.h"
#include "dataprep/motion/feature_layout.h"
#include "dataprep/motion/quaternion.h"
#include "dataprep/motion/recovery.h"
#include "tests/dataprep_motion/motion_fixtures.h"

namespace mg {
namespace {

using test::D, test::J, test::jt;
constexpr int64_t kWrapRow = 142;

struct WrapClip {
  int64_t rows = 0;
  std::vector<float> feats;    // (199, 263)
  std::vector<float> joints;   // recover_from_ric(feats), (199, 22, 3)
  RecoveredRoot root;
};

WrapClip load_wrap_clip() {
  WrapClip c;
  std::vector<int64_t> shape;
  c.feats = read_npy_f32(test::fixture("momask/000612.npy"), &shape);
  c.rows = shape.at(0);
  c.joints = recover_from_ric(c.feats.data(), c.rows, D);
  c.root = recover_root(c.feats.data(), c.rows, D);
  return c;
}


// C-09 measure for one row, with q from docs/motion-representation.md#root-integration.
double velocity_error(const WrapClip& c, int64_t t) {
  const FeatureLayout L = FeatureLayout::for_joints(J);
  auto q = [&](int64_t i) {
    return Quat<float>{c.root.quat[4 * i], 0.f, c.root.quat[4 * i + 2], 0.f};
  };
  double m = 0;
  for (int j = 0; j < J; ++j) {
    Vec3<float> v = qrot(q(t), jt(c.joints, t + 1, j) - jt(c.joints, t, j));
    for (int k = 0; k < 3; ++k)
      m = std::max(m, std::abs(double((&v.x)[k]) - c.feats[t * D + L.vel_index(j, k)]));
  }
  Vec3<float> v = qrot(q(t + 1), jt(c.joints, t + 1, 0) - jt(c.joints, t, 0));
  return std::max({m, std::abs(double(v.x) - c.feats[t * D + 1]),
                   std::abs(double(v.z) - c.feats[t * D + 2])});
}

TEST(YawWrap, C18a_WrappedStepIsStoredNegated) {
  MG_REQUIRE_FIXTURES();
  WrapClip c = load_wrap_clip();
  ASSERT_EQ(c.rows, 199);
  const double expected[5] = {0.04119373, 0.04350377, -0.04544624, 0.04688071, 0.04769247};
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(c.feats[(140 + i) * D], expected[i], 1e-7) << 140 + i;
}

TEST(YawWrap, C18b_RecoveredBodyIsConsistent) {
  MG_REQUIRE_FIXTURES();
  WrapClip c = load_wrap_clip();
  const Skeleton& sk = humanml3d_skeleton();
  const auto& off = humanml3d_target_offsets();
  double m = 0;
  float min_y = c.joints[1];
  for (int64_t t = 0; t < c.rows; ++t)
    for (int j = 0; j < J; ++j) {
      min_y = std::min(min_y, jt(c.joints, t, j).y);
      if (j == 0) continue;
      Vec3<float> d = jt(c.joints, t, j) - jt(c.joints, t, sk.parents[j]);
      double len = std::sqrt(double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z);
      m = std::max(m, std::abs(len - (std::abs(off[j][0]) + std::abs(off[j][1]) + std::abs(off[j][2]))));
    }
  EXPECT_LT(m, 1e-5);
  EXPECT_EQ(min_y, 0.f);
  EXPECT_EQ(c.joints[0], 0.f);
  EXPECT_NEAR(c.joints[1], 0.9258162, 1e-7);
  EXPECT_EQ(c.joints[2], 0.f);
}

TEST(YawWrap, C18c_VelocitiesConsistentExceptAtTheWrap) {
  MG_REQUIRE_FIXTURES();
  WrapClip c = load_wrap_clip();
  double m = 0;
  for (int64_t t = 0; t + 1 < c.rows; ++t)
    if (t != kWrapRow) m = std::max(m, velocity_error(c, t));
  EXPECT_LT(m, 1e-5);
  EXPECT_GT(velocity_error(c, kWrapRow), 1e-2);
}

TEST(YawWrap, C18d_OneContactMismatchAtTheWrap) {
  MG_REQUIRE_FIXTURES();
  WrapClip c = load_wrap_clip();
  const int feet[4] = {7, 10, 8, 11};
  std::vector<std::pair<int64_t, int>> mismatches;
  for (int64_t t = 0; t + 1 < c.rows; ++t)
    for (int k = 0; k < 4; ++k) {
      Vec3<float> d = jt(c.joints, t + 1, feet[k]) - jt(c.joints, t, feet[k]);
      float bit = double(d.x * d.x + d.y * d.y + d.z * d.z) < 0.002 ? 1.f : 0.f;
      if (bit != c.feats[t * D + 259 + k]) mismatches.push_back({t, 259 + k});
    }
  ASSERT_EQ(mismatches.size(), 1u);
  EXPECT_EQ(mismatches[0].first, kWrapRow);
  EXPECT_EQ(mismatches[0].second, 262);
}

TEST(YawWrap, C18e_RecoverFromRotDivergesAfterTheWrap) {
  MG_REQUIRE_FIXTURES();
  WrapClip c = load_wrap_clip();
  auto rot = recover_from_rot(c.feats.data(), c.rows, D, humanml3d_skeleton(),
                              target_offsets(humanml3d_skeleton(), test::target_frame()));
  double before = test::max_abs_diff(rot.data(), c.joints.data(), (kWrapRow + 1) * J * 3);
  EXPECT_LT(before, 1e-5);
  for (int64_t t = kWrapRow + 1; t < c.rows; ++t)
    EXPECT_GT(test::max_abs_diff(&rot[t * J * 3], &c.joints[t * J * 3], J * 3), 0.05) << t;
}

TEST(YawWrap, C18f_RotGroupIsLocalRotationsUpToTheWrap) {
  MG_REQUIRE_FIXTURES();
  WrapClip c = load_wrap_clip();
  const FeatureLayout L = FeatureLayout::for_joints(J);
  double m = 0;
  float loc[J * 4], six[6];
  for (int64_t t = 0; t <= kWrapRow; ++t) {
    local_rotations(&c.joints[t * J * 3], &c.root.quat[4 * t], humanml3d_skeleton(), loc);
    for (int j = 1; j < J; ++j) {
      const float* q = loc + 4 * j;
      matrix_to_six(quat_to_matrix(Quat<float>{q[0], q[1], q[2], q[3]}), six);
      for (int k = 0; k < 6; ++k)
        m = std::max(m, std::abs(double(six[k]) - c.feats[t * D + L.rot_index(j, k)]));
    }
  }
  EXPECT_LT(m, 5e-5);
}

TEST(YawWrap, C18g_ReextractionBeforeTheWindowReachesTheWrap) {
  MG_REQUIRE_FIXTURES();
  WrapClip c = load_wrap_clip();
  auto f = test::extract(c.joints, c.rows);
  EXPECT_LT(test::max_diff_cols(f, c.feats, D, 0, 62, test::all_columns(D)), 5e-5);
}

}  // namespace
}  // namespace mg
