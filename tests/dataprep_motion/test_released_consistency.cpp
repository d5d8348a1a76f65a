// Recovery and consistency checks on the files as released (C-04 ... C-12,
// docs/motion-representation.md#checks), on 012314 (current release) and 000000 (early 2022,
// float64 features).
#include <gtest/gtest.h>

#include <cmath>

#include "dataprep/motion/extraction_steps.h"
#include "dataprep/motion/feature_layout.h"
#include "dataprep/motion/quaternion.h"
#include "dataprep/motion/recovery.h"
#include "tests/dataprep_motion/motion_fixtures.h"

namespace mg {
namespace {

using test::D, test::J, test::jt;
const FeatureLayout L = FeatureLayout::for_joints(J);

Quat<float> q_at(const RecoveredRoot& r, int64_t t) {
  return {r.quat[4 * t], r.quat[4 * t + 1], r.quat[4 * t + 2], r.quat[4 * t + 3]};
}

TEST(ReleasedClips, C04_RecoverFromRicMatchesNewJoints) {
  MG_REQUIRE_FIXTURES();
  for (const auto& c : test::released_clips()) {
    auto rec = recover_from_ric(c.feats.data(), c.rows, D);
    EXPECT_LT(test::max_abs_diff(rec.data(), c.joints.data(), c.rows * J * 3), 1e-5) << c.name;
  }
}

TEST(ReleasedClips, C05_RicIsRootRelativeInRootFrame) {
  MG_REQUIRE_FIXTURES();
  for (const auto& c : test::released_clips()) {
    RecoveredRoot root = recover_root(c.feats.data(), c.rows, D);
    double m = 0;
    for (int64_t t = 0; t < c.rows; ++t) {
      Vec3<float> r = jt(c.joints, t, 0);
      for (int j = 1; j < J; ++j) {
        Vec3<float> p = jt(c.joints, t, j);
        Vec3<float> v = qrot(q_at(root, t), Vec3<float>{p.x - r.x, p.y, p.z - r.z});
        const float* f = &c.feats[t * D + L.ric_index(j, 0)];
        m = std::max({m, std::abs(double(v.x - f[0])), std::abs(double(v.y - f[1])),
                      std::abs(double(v.z - f[2]))});
      }
    }
    EXPECT_LT(m, 1e-5) << c.name;
  }
}

TEST(ReleasedClips, C06_BoneLengthsAreTheTargetLengths) {
  MG_REQUIRE_FIXTURES();
  const Skeleton& sk = humanml3d_skeleton();
  const auto& off = humanml3d_target_offsets();
  for (const auto& c : test::released_clips()) {
    double m = 0;
    for (int64_t t = 0; t < c.rows; ++t)
      for (int j = 1; j < J; ++j) {
        Vec3<float> d = jt(c.joints, t, j) - jt(c.joints, t, sk.parents[j]);
        double len = std::sqrt(double(d.x) * d.x + double(d.y) * d.y + double(d.z) * d.z);
        double target = std::abs(off[j][0]) + std::abs(off[j][1]) + std::abs(off[j][2]);
        m = std::max(m, std::abs(len - target));
      }
    EXPECT_LT(m, 1e-5) << c.name;
  }
}

// Largest |a[t] - half-angle of r[t]| (wrapped) for t = first .. T_src - 82, r from
// new_joints.
double heading_error(const test::ReleasedClip& c, const RootRotationOptions& opts,
                     int64_t first = 1) {
  RecoveredRoot root = recover_root(c.feats.data(), c.rows, D);
  std::vector<float> rot(size_t(c.rows * 4));
  std::vector<double> scratch;
  root_rotations(c.joints.data(), c.rows, humanml3d_skeleton(), rot.data(), scratch, opts);
  const int64_t t_src = c.rows + 1;
  double m = 0;
  for (int64_t t = first; t <= t_src - 82; ++t) {
    double a = std::atan2(double(root.quat[4 * t + 2]), double(root.quat[4 * t]));
    double h = std::atan2(double(rot[4 * t + 2]), double(rot[4 * t]));
    m = std::max(m, std::abs(std::remainder(a - h, 2 * M_PI)));
  }
  return m;
}

TEST(ReleasedClips, C07_HeadingFollowsSmoothedRootRotation) {
  MG_REQUIRE_FIXTURES();
  for (const auto& c : test::released_clips()) EXPECT_LT(heading_error(c, {}), 1e-5) << c.name;
}

TEST(ReleasedClips, C07n_HipSignAndSmoothingAreNeeded) {
  MG_REQUIRE_FIXTURES();
  for (const auto& c : test::released_clips()) {
    RootRotationOptions plain_hips;
    plain_hips.hip_sign_quirk = false;
    RootRotationOptions unsmoothed;
    unsmoothed.smooth = false;
    EXPECT_GT(heading_error(c, plain_hips), 0.05) << c.name;
    EXPECT_GT(heading_error(c, unsmoothed), 0.05) << c.name;
    // r[0] = identity is what makes row 0 carry the large yaw step (step 5 of
    // docs/motion-representation.md#root-rotation).
    RootRotationOptions smoothed_first;
    smoothed_first.identity_first = false;
    EXPECT_LT(heading_error(c, {}, 0), 1e-5) << c.name;
    EXPECT_GT(heading_error(c, smoothed_first, 0), 0.05) << c.name;
  }
}

TEST(RootRotation, GaussianWeightsOfTheSpec) {
  const auto& w = gaussian_weights();
  EXPECT_NEAR(w[80], 0.01994824855480495, 1e-16);
  EXPECT_NEAR(w[0], 6.691891882247351e-6, 1e-18);
  EXPECT_EQ(w[0], w[160]);
  double sum = 0;
  for (double v : w) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-15);
}

TEST(ReleasedClips, C08_FootContactsFromNewJoints) {
  MG_REQUIRE_FIXTURES();
  const Skeleton& sk = humanml3d_skeleton();
  const int feet[4] = {sk.foot_left[0], sk.foot_left[1], sk.foot_right[0], sk.foot_right[1]};
  for (const auto& c : test::released_clips()) {
    int mismatches = 0;
    for (int64_t t = 0; t + 1 < c.rows; ++t)
      for (int k = 0; k < 4; ++k) {
        Vec3<float> d = jt(c.joints, t + 1, feet[k]) - jt(c.joints, t, feet[k]);
        float bit = double(d.x * d.x + d.y * d.y + d.z * d.z) < 0.002 ? 1.f : 0.f;
        mismatches += bit != c.feats[t * D + 259 + k];
      }
    EXPECT_EQ(mismatches, 0) << c.name;
  }
}

// C-09 measure for row t: the vel group against rot(q[t], J[t+1] - J[t]) and dims 1-2
// against rot(q[t+1], root step).
double velocity_error(const std::vector<float>& feats, const std::vector<float>& joints,
                      const RecoveredRoot& root, int64_t t) {
  double m = 0;
  for (int j = 0; j < J; ++j) {
    Vec3<float> v = qrot(q_at(root, t), jt(joints, t + 1, j) - jt(joints, t, j));
    const float* f = &feats[t * D + L.vel_index(j, 0)];
    m = std::max({m, std::abs(double(v.x - f[0])), std::abs(double(v.y - f[1])),
                  std::abs(double(v.z - f[2]))});
  }
  Vec3<float> v = qrot(q_at(root, t + 1), jt(joints, t + 1, 0) - jt(joints, t, 0));
  return std::max({m, std::abs(double(v.x - feats[t * D + 1])),
                   std::abs(double(v.z - feats[t * D + 2]))});
}

TEST(ReleasedClips, C09_VelocitiesMatchJointSteps) {
  MG_REQUIRE_FIXTURES();
  for (const auto& c : test::released_clips()) {
    RecoveredRoot root = recover_root(c.feats.data(), c.rows, D);
    double m = 0;
    for (int64_t t = 0; t + 1 < c.rows; ++t) m = std::max(m, velocity_error(c.feats, c.joints, root, t));
    EXPECT_LT(m, 1e-5) << c.name;
  }
}

TEST(ReleasedClips, C10_RecoverFromRotMatchesNewJoints) {
  MG_REQUIRE_FIXTURES();
  const Skeleton& sk = humanml3d_skeleton();
  auto off = target_offsets(sk, test::target_frame());
  for (const auto& c : test::released_clips()) {
    auto rec = recover_from_rot(c.feats.data(), c.rows, D, sk, off);
    EXPECT_LT(test::max_abs_diff(rec.data(), c.joints.data(), c.rows * J * 3), 1e-5) << c.name;
  }
}

// Largest difference of the rot group rows [0, rows) against six(mat(loc))
// (docs/motion-representation.md#local-rotations) applied to `joints` with r = q of
// #root-integration.
double rot_group_error(const std::vector<float>& feats, const std::vector<float>& joints,
                       int64_t rows) {
  RecoveredRoot root = recover_root(feats.data(), rows, D);
  double m = 0;
  float loc[J * 4], six[6];
  for (int64_t t = 0; t < rows; ++t) {
    local_rotations(&joints[size_t(t * J * 3)], &root.quat[4 * t], humanml3d_skeleton(), loc);
    for (int j = 1; j < J; ++j) {
      const float* q = loc + 4 * j;
      matrix_to_six(quat_to_matrix(Quat<float>{q[0], q[1], q[2], q[3]}), six);
      for (int k = 0; k < 6; ++k)
        m = std::max(m, std::abs(double(six[k]) - feats[t * D + L.rot_index(j, k)]));
    }
  }
  return m;
}

TEST(ReleasedClips, C11_RotGroupIsLocalRotationsOfNewJoints) {
  MG_REQUIRE_FIXTURES();
  for (const auto& c : test::released_clips())
    EXPECT_LT(rot_group_error(c.feats, c.joints, c.rows), 5e-5) << c.name;
}

TEST(ReleasedClips, C12_ExactChannels) {
  MG_REQUIRE_FIXTURES();
  for (const auto& c : test::released_clips()) {
    for (int64_t t = 0; t < c.rows; ++t) {
      const float* f = &c.feats[t * D];
      ASSERT_EQ(f[3], jt(c.joints, t, 0).y) << c.name << " row " << t;
      for (int j = 1; j < J; ++j) ASSERT_EQ(f[L.ric_index(j, 1)], jt(c.joints, t, j).y);
      if (t + 1 < c.rows) {
        for (int j = 0; j < J; ++j)
          ASSERT_EQ(f[L.vel_index(j, 1)], jt(c.joints, t + 1, j).y - jt(c.joints, t, j).y)
              << c.name << " row " << t << " joint " << j;
      }
      for (int k = 0; k < 4; ++k) ASSERT_TRUE(f[259 + k] == 0.f || f[259 + k] == 1.f);
      for (int j = 1; j < J; ++j) {
        const float* s = f + L.rot_index(j, 0);
        Vec3<double> a{s[0], s[1], s[2]}, b{s[3], s[4], s[5]};
        EXPECT_NEAR(squared_norm(a), 1.0, 1e-5);
        EXPECT_NEAR(squared_norm(b), 1.0, 1e-5);
        EXPECT_NEAR(dot(a, b), 0.0, 1e-5);
      }
    }
  }
}

}  // namespace
}  // namespace mg
