// Extraction on synthetic motions: the yaw-wrap quirk reproduced by the extractor, KIT-ML
// (251-D) consistency, error reporting (docs/motion-representation.md#failure-cases), and feature
// layout arithmetic (#feature-layout).
#include <gtest/gtest.h>

#include "core/error.h"
#include "dataprep/motion/extraction_steps.h"
#include "dataprep/motion/feature_layout.h"
#include "dataprep/motion/features.h"
#include "dataprep/motion/recovery.h"
#include "tests/dataprep_motion/motion_fixtures.h"
#include "tests/dataprep_motion/synthetic_motion.h"

namespace mg {
namespace {

TEST(FeatureLayout, OffsetsForBothDatasets) {
  auto h = FeatureLayout::for_dim(263);
  EXPECT_EQ(h.joints, 22);
  EXPECT_EQ(h.rot, 67);
  EXPECT_EQ(h.vel, 193);
  EXPECT_EQ(h.contacts, 259);
  auto k = FeatureLayout::for_dim(251);
  EXPECT_EQ(k.joints, 21);
  EXPECT_EQ(k.rot, 64);
  EXPECT_EQ(k.vel, 184);
  EXPECT_EQ(k.contacts, 247);
  EXPECT_EQ(k.vel_index(20, 2), 246);
  EXPECT_THROW(FeatureLayout::for_dim(262), Error);
}

TEST(Skeletons, ConstantsByName) {
  const Skeleton& h = skeleton_by_name("humanml3d");
  EXPECT_EQ(h.joints, 22);
  EXPECT_EQ(h.feature_dim, 263);
  EXPECT_EQ(h.parents[15], 12);
  EXPECT_EQ(h.chains.size(), 5u);
  const Skeleton& k = skeleton_by_name("kit");
  EXPECT_EQ(k.joints, 21);
  EXPECT_EQ(k.feature_dim, 251);
  EXPECT_EQ(k.contact_threshold, 0.05);
  EXPECT_EQ(k.fps, 12.5);
  EXPECT_THROW(skeleton_by_name("smpl"), Error);
  // Every bone's raw direction is a signed unit axis (the rest pose of
  // docs/motion-representation.md#skeletons).
  for (const Skeleton* sk : {&h, &k})
    for (int j = 1; j < sk->joints; ++j)
      EXPECT_EQ(std::abs(sk->raw[j][0]) + std::abs(sk->raw[j][1]) + std::abs(sk->raw[j][2]), 1.0);
  EXPECT_THROW(target_offsets(h, std::vector<double>(63)), Error);
}

// A steady turn crossing heading ±180°: every yaw step has the same sign except the row
// where the heading wraps, which the quirk stores negated (docs/motion-representation.md#root-channels).
TEST(SyntheticMotion, YawWrapQuirkIsReproduced) {
  const Skeleton& sk = humanml3d_skeleton();
  const int64_t T = 140;
  auto joints = test::synthetic_motion(sk, humanml3d_target_offsets(), T, 0.05);
  auto m = extract_features(joints, T, sk, humanml3d_target_offsets(), "turn");
  int positive = 0;
  for (int64_t t = 1; t < m.rows; ++t) positive += m.features[t * m.dim] > 0;
  EXPECT_EQ(positive, 1);
}

// recover_from_ric of the features returns the canonical positions G
// (docs/motion-representation.md#recover_from_ric), and recover_from_rot agrees with it when no yaw
// wraps; checked on both skeletons.
void check_round_trip(const Skeleton& sk, const std::vector<std::array<double, 3>>& off,
                      double scale) {
  const int64_t T = 90;
  const int J = sk.joints;
  auto joints = test::synthetic_motion(sk, off, T, 0.01, 0.3, scale);
  auto m = extract_features(joints, T, sk, off, "round-trip");
  ASSERT_EQ(m.dim, 12 * J - 1);
  std::vector<double> pos(joints.size());
  std::vector<float> g(joints.size());
  retarget_skeleton(joints.data(), T, sk, off, pos.data());
  canonicalize(pos.data(), T, sk, g.data());
  auto ric = recover_from_ric(m.features.data(), m.rows, m.dim);
  auto rot = recover_from_rot(m.features.data(), m.rows, m.dim, sk, off);
  EXPECT_LT(test::max_abs_diff(ric.data(), g.data(), m.rows * J * 3), 2e-5 * scale) << sk.name;
  EXPECT_LT(test::max_abs_diff(rot.data(), ric.data(), m.rows * J * 3), 2e-5 * scale) << sk.name;
}

TEST(SyntheticMotion, RoundTripHumanML3D) {
  check_round_trip(humanml3d_skeleton(), humanml3d_target_offsets(), 1.0);
}

TEST(SyntheticMotion, RoundTripKit) {
  // KIT target lengths are not public (docs/motion-representation.md#kit-ml-skeleton): any lengths
  // in MMM-like units do, as long as the shoulders are wider than the hips (the root rotation
  // relies on it, docs/motion-representation.md#root-rotation).
  const Skeleton& sk = kit_skeleton();
  std::vector<std::array<double, 3>> off(sk.joints);
  for (int j = 0; j < sk.joints; ++j) {
    double len = (j == 11 || j == 16) ? 80.0 : (j == 5 || j == 8) ? 180.0 : 120.0 + 13.0 * j;
    for (int c = 0; c < 3; ++c) off[j][c] = len * sk.raw[j][c];
  }
  check_round_trip(sk, off, 600.0);
}

// Expects extract_features to throw a BadInput mg::Error whose text holds all `parts`.
void expect_error(const std::vector<double>& joints, int64_t frames,
                  const std::vector<std::string>& parts) {
  try {
    extract_features(joints, frames, humanml3d_skeleton(), humanml3d_target_offsets(), "clip42");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    for (const auto& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}

TEST(ExtractionErrors, TooFewFrames) {
  auto j = test::synthetic_motion(humanml3d_skeleton(), humanml3d_target_offsets(), 1, 0.0);
  expect_error(j, 1, {"clip42", "at least 2"});
  expect_error({}, 0, {"clip42", "at least 2"});
}

TEST(ExtractionErrors, NonFiniteFrameIsNamed) {
  auto j = test::synthetic_motion(humanml3d_skeleton(), humanml3d_target_offsets(), 20, 0.0);
  j[(7 * 22 + 3) * 3 + 1] = std::nan("");
  expect_error(j, 20, {"clip42", "frame 7", "NaN"});
  j[(7 * 22 + 3) * 3 + 1] = 0;
  j[(2 * 22 + 9) * 3] = INFINITY;
  expect_error(j, 20, {"clip42", "frame 2"});
}

TEST(ExtractionErrors, WrongJointCount) {
  auto j = test::synthetic_motion(kit_skeleton(), std::vector<std::array<double, 3>>(21, {0, 0.1, 0}), 20, 0.0);
  expect_error(j, 20, {"clip42", "21 joints per frame", "expected 22"});
}

TEST(ExtractionErrors, ZeroLengthBone) {
  auto j = test::synthetic_motion(humanml3d_skeleton(), humanml3d_target_offsets(), 20, 0.0);
  for (int c = 0; c < 3; ++c) j[(5 * 22 + 4) * 3 + c] = j[(5 * 22 + 1) * 3 + c];
  expect_error(j, 20, {"clip42", "degenerate pose at frame 5"});
}

TEST(ExtractionErrors, BoneOppositeItsRestDirection) {
  // L_knee straight above L_hip: between((0,-1,0), (0,1,0)) is undefined upstream.
  auto j = test::synthetic_motion(humanml3d_skeleton(), humanml3d_target_offsets(), 20, 0.0);
  for (int c = 0; c < 3; ++c) j[(3 * 22 + 4) * 3 + c] = j[(3 * 22 + 1) * 3 + c];
  j[(3 * 22 + 4) * 3 + 1] += 0.4;
  expect_error(j, 20, {"clip42", "degenerate pose at frame 3", "opposite"});
}

}  // namespace
}  // namespace mg

namespace mg {
namespace {

// The root rotation (docs/motion-representation.md#root-rotation) on a clip shorter than the filter
// radius: r against SciPy's gaussian_filter1d (mode "nearest") applied by python3 to the same G.
TEST(RootRotation, ShortClipMatchesScipyNearestMode) {
  MG_REQUIRE_PYTHON("numpy,scipy");
  const Skeleton& sk = humanml3d_skeleton();
  const int64_t T = 30;
  auto joints = test::synthetic_motion(sk, humanml3d_target_offsets(), T, 0.08);
  std::vector<float> g(joints.begin(), joints.end()), rot(size_t(T * 4));
  std::vector<double> scratch;
  root_rotations(g.data(), T, sk, rot.data(), scratch);
  test::TempDir dir;
  write_npy_f32(dir / "g.npy", g.data(), {T, 22, 3});
  write_npy_f32(dir / "r.npy", rot.data(), {T, 4});
  auto r = test::run_python(
      "import numpy as np\n"
      "from scipy.ndimage import gaussian_filter1d\n"
      "g = np.load('" + dir / "g.npy" + "')\n"
      "a = (g[:, 1] - g[:, 2]) + (g[:, 17] - g[:, 16])\n"
      "a = a / np.sqrt((a ** 2).sum(-1))[:, None]\n"
      "f = gaussian_filter1d(np.cross(np.array([[0, 1, 0]]), a), 20, axis=0, mode='nearest')\n"
      "f = f / np.linalg.norm(f, axis=-1, keepdims=True)\n"
      "psi = np.arctan2(f[:, 0], f[:, 2])\n"
      "want = np.stack([np.cos(-psi / 2), 0 * psi, np.sin(-psi / 2), 0 * psi], -1)\n"
      "want[0] = [1, 0, 0, 0]\n"
      "got = np.load('" + dir / "r.npy" + "')\n"
      "err = np.abs(got - want).max()\n"
      "assert err < 1e-6, err\n"
      "print('ok', err)\n");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("ok"), std::string::npos) << r.output;
}

TEST(SyntheticMotion, TwoFramesGiveOneRow) {
  const Skeleton& sk = humanml3d_skeleton();
  auto joints = test::synthetic_motion(sk, humanml3d_target_offsets(), 2, 0.02);
  auto m = extract_features(joints, 2, sk, humanml3d_target_offsets(), "two");
  ASSERT_EQ(m.rows, 1);
  ASSERT_EQ(m.features.size(), 263u);
  for (float v : m.features) EXPECT_TRUE(std::isfinite(v));
  // Both frames smooth to the same forward, so r[1] is the smoothed heading and row 0 holds its
  // mismatch with the initial facing (docs/motion-representation.md#initial-facing; nonzero because
  // of the hip-sign quirk).
  EXPECT_NE(m.features[0], 0.f);
  EXPECT_LT(std::abs(m.features[0]), 0.5f);
}

}  // namespace
}  // namespace mg
