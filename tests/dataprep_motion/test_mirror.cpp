// Mirroring (docs/motion-representation.md#mirroring): mirroring raw joints (x negation +
// left/right swap) and its effect on the features of a left/right-symmetric skeleton.
#include <gtest/gtest.h>

#include <random>

#include "core/error.h"
#include "dataprep/motion/extraction_steps.h"
#include "dataprep/motion/feature_layout.h"
#include "dataprep/motion/features.h"
#include "dataprep/motion/mirror.h"
#include "tests/dataprep_motion/synthetic_motion.h"

namespace mg {
namespace {

TEST(Mirror, TwiceIsIdentity) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int joints : {21, 22, 24, 52}) {
    std::vector<double> p(size_t(5 * joints * 3));
    for (double& v : p) v = u(rng);
    auto once = mirrored_joints(p, 5, joints);
    EXPECT_NE(once, p);
    EXPECT_EQ(mirrored_joints(once, 5, joints), p) << joints;
  }
}

TEST(Mirror, NegatesXAndSwapsPairs) {
  // Joint j at (j, 10 + j, 20 + j): after mirroring, slot 1 holds the old joint 2.
  std::vector<double> p(52 * 3);
  for (int j = 0; j < 52; ++j) p[3 * j] = j, p[3 * j + 1] = 10 + j, p[3 * j + 2] = 20 + j;
  auto m = mirrored_joints(p, 1, 52);
  EXPECT_EQ(m[0], -0.0);
  EXPECT_EQ(m[3 * 1], -2.0);
  EXPECT_EQ(m[3 * 1 + 1], 12.0);
  EXPECT_EQ(m[3 * 21 + 2], 40.0);  // R_wrist <- L_wrist (20)
  EXPECT_EQ(m[3 * 3], -3.0);       // spine keeps its slot
  // Hands: finger k of the left hand (22 + i) pairs with finger k of the right (37 + i).
  EXPECT_EQ(m[3 * 22], -37.0);
  EXPECT_EQ(m[3 * 51], -36.0);
  auto pairs = mirror_pairs_for(52);
  EXPECT_EQ(pairs.size(), 8u + 15u);
  EXPECT_EQ(mirror_pairs_for(22).size(), 8u);
  EXPECT_EQ(mirrored_id("000021"), "M000021");
}

TEST(Mirror, UnsupportedJointCountIsAnError) {
  EXPECT_THROW(mirror_pairs_for(23), Error);
  EXPECT_THROW(mirrored_joints(std::vector<double>(10), 1, 22), Error);
}

// With left and right bones of equal target length (and a source whose legs are equal),
// extraction commutes with mirroring: contacts swap sides, ric x flips sign and swaps,
// the yaw step flips sign, heights are unchanged.
TEST(Mirror, SymmetricSkeletonSwapsFeatureSides) {
  const Skeleton& sk = humanml3d_skeleton();
  auto off = humanml3d_target_offsets();
  for (const auto& pr : sk.mirror_pairs) {
    double len = 0.5 * (std::abs(off[pr[0]][0] + off[pr[0]][1] + off[pr[0]][2]) +
                        std::abs(off[pr[1]][0] + off[pr[1]][1] + off[pr[1]][2]));
    for (int s = 0; s < 2; ++s)
      for (int c = 0; c < 3; ++c) off[pr[s]][c] = len * sk.raw[pr[s]][c];
  }
  const int64_t T = 60;
  auto p = test::synthetic_motion(sk, off, T, 0.02);
  // Swing the left foot (not a scale bone) hard on some frames: its contact bit varies
  // while the right foot's stays on, so a side swap is visible.
  for (int64_t t = 0; t < T; ++t) p[size_t((t * 22 + 10) * 3 + 2)] += 0.3 * std::sin(0.5 * t);
  // Equalize the source's bone lengths too, so the retargeting scale is mirror-invariant.
  std::vector<double> sym(p.size());
  retarget_skeleton(p.data(), T, sk, off, sym.data());
  auto a = extract_features(sym, T, sk, off, "a");
  auto b = extract_features(mirrored_joints(sym, T, 22), T, sk, off, "Ma");
  const FeatureLayout L = FeatureLayout::for_joints(22);
  std::vector<int> swap(22);
  for (int j = 0; j < 22; ++j) swap[j] = j;
  for (const auto& pr : sk.mirror_pairs) swap[pr[0]] = pr[1], swap[pr[1]] = pr[0];
  int left_moving = 0, sides_differ = 0;
  for (int64_t t = 0; t < a.rows; ++t) {
    left_moving += a.features[t * 263 + 260] == 0.f;
    sides_differ += a.features[t * 263 + 260] != a.features[t * 263 + 262];
  }
  EXPECT_GT(left_moving, 5);
  EXPECT_GT(sides_differ, 5);
  for (int64_t t = 0; t < a.rows; ++t) {
    const float* fa = &a.features[t * 263];
    const float* fb = &b.features[t * 263];
    EXPECT_EQ(fb[259], fa[261]);
    EXPECT_EQ(fb[260], fa[262]);
    EXPECT_EQ(fb[261], fa[259]);
    EXPECT_EQ(fb[262], fa[260]);
    EXPECT_NEAR(fb[0], -fa[0], 1e-6);
    EXPECT_NEAR(fb[3], fa[3], 1e-6);
    for (int j = 1; j < 22; ++j) {
      EXPECT_NEAR(fb[L.ric_index(j, 0)], -fa[L.ric_index(swap[j], 0)], 1e-5) << t << " " << j;
      EXPECT_NEAR(fb[L.ric_index(j, 1)], fa[L.ric_index(swap[j], 1)], 1e-5);
      EXPECT_NEAR(fb[L.ric_index(j, 2)], fa[L.ric_index(swap[j], 2)], 1e-5);
    }
  }
}

}  // namespace
}  // namespace mg
