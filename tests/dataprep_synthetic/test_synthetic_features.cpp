// The synthetic clips go through the real HumanML3D feature extraction
// (docs/motion-representation.md#extraction) without degenerate poses, and the features say what
// the captions say.
#include <gtest/gtest.h>

#include <cmath>

#include "dataprep/motion/features.h"
#include "dataprep/synthetic/synthetic.h"
#include "tests/dataprep_synthetic/clip_measures.h"

namespace mg {
namespace {

constexpr int kDim = 263;

double column_mean(const ExtractedMotion& m, int col) {
  double s = 0;
  for (int64_t r = 0; r < m.rows; ++r) s += m.features[r * kDim + col];
  return s / static_cast<double>(m.rows);
}

TEST(SyntheticFeatures, EveryClipExtractsToFiniteFeatures) {
  SyntheticOptions o;
  o.clips_per_family = 6;
  o.framing = 0;  // the walk checks below measure the captioned action
  for (const RawClip& c : generate_synthetic(o)) {
    const ExtractedMotion m =
        extract_features(c.positions, c.frames, humanml3d_skeleton(), humanml3d_target_offsets(), c.id);
    ASSERT_EQ(m.rows, c.frames - 1) << c.id;
    ASSERT_EQ(m.dim, kDim);
    for (float v : m.features) ASSERT_TRUE(std::isfinite(v)) << c.id;
    ASSERT_TRUE(std::isfinite(column_mean(m, 0))) << c.id;
    if (c.id.rfind("walk", 0) == 0) {
      // dim 2: forward root velocity in the facing frame; 259-262: foot contacts.
      const double forward = column_mean(m, 2);
      if (test::captions_say(c, "backward")) {
        EXPECT_LT(forward, -0.02) << c.id;
      } else {
        EXPECT_GT(forward, 0.02) << c.id;
      }
      for (int col = 259; col <= 262; ++col) {
        EXPECT_GT(column_mean(m, col), 0.15) << c.id << " contact dim " << col;
        EXPECT_LT(column_mean(m, col), 0.95) << c.id << " contact dim " << col;
      }
    }
  }
}

}  // namespace
}  // namespace mg
