// BVH writer: round trips through our reader and an independent python FK, resampling.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "core/error.h"
#include "dataprep/bvh/bvh_reader.h"
#include "dataprep/bvh/bvh_writer.h"
#include "dataprep/bvh/mat3.h"
#include "tests/common/test_env.h"
#include "tests/dataprep_bvh/bvh_test_util.h"

namespace mg {
namespace {

using test::kParents;

// (T, 22, 3) positions of a body with fixed bone lengths: forward kinematics of smooth
// random joint rotations (each joint rotates its children rigidly, as SMPL does) and a
// wandering root.
std::vector<double> random_motion(int64_t T, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::array<rot3::Vec3, 22> off, axis;
  std::array<double, 22> amp, freq, phase;
  for (int j = 0; j < 22; ++j) {
    off[j] = {u(rng) * 0.2, u(rng) * 0.2, u(rng) * 0.2};
    axis[j] = rot3::normalized({u(rng), u(rng), u(rng)});
    amp[j] = 1.2 * u(rng), freq[j] = 0.5 + 0.5 * u(rng), phase[j] = 3 * u(rng);
  }
  std::vector<double> p(static_cast<size_t>(T) * 66);
  for (int64_t t = 0; t < T; ++t) {
    std::array<rot3::Mat3, 22> g;
    std::array<rot3::Vec3, 22> x;
    for (int j = 0; j < 22; ++j) {
      const rot3::Mat3 local = rot3::axis_angle(axis[j], amp[j] * std::sin(freq[j] * t * 0.2 + phase[j]));
      if (kParents[j] < 0) {
        g[j] = rot3::mul(rot3::axis_rotation(1, 0.05 * t), local);
        x[j] = {0.3 * std::sin(0.1 * t), 0.9 + 0.05 * std::cos(0.3 * t), 0.04 * t};
      } else {
        g[j] = rot3::mul(g[kParents[j]], local);
        x[j] = rot3::add(x[kParents[j]], rot3::apply(g[kParents[j]], off[j]));
      }
      for (int a = 0; a < 3; ++a) p[(t * 22 + j) * 3 + a] = x[j][a];
    }
  }
  return p;
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0;
  for (size_t i = 0; i < std::min(a.size(), b.size()); ++i) worst = std::max(worst, std::fabs(a[i] - b[i]));
  return worst;
}

TEST(BvhWriter, RoundTripThroughReaderReproducesPositions) {
  const int64_t T = 60;
  const std::vector<double> p = random_motion(T, 3);
  const BvhMotion m = parse_bvh(smpl22_to_bvh(p, T, 20.0), "rt.bvh");
  EXPECT_EQ(m.joints.size(), 22u + 4);  // + L/R_HipRoot, L/R_CollarRoot helpers
  EXPECT_EQ(m.end_sites.size(), 5u);
  EXPECT_EQ(m.channels, 6 + 25 * 3);
  EXPECT_DOUBLE_EQ(m.frame_time, 0.05);
  EXPECT_EQ(map_bvh_skeleton(m).profile, "smpl22");
  int64_t frames = 0;
  const std::vector<double> back = bvh_to_smpl22(m, 0, &frames);
  ASSERT_EQ(frames, T);
  EXPECT_LT(max_abs_diff(back, p), 1e-5);
}

TEST(BvhWriter, WrittenFileMatchesIndependentPythonFk) {
  MG_REQUIRE_PYTHON("numpy,scipy");
  const int64_t T = 12;
  const std::vector<double> p = random_motion(T, 11);
  test::TempDir dir("bvhw");
  const std::string path = dir / "out.bvh";
  write_bvh(path, p, T, 20.0);
  const BvhMotion m = read_bvh(path);
  std::string log;
  const std::vector<int> frames = {0, 5, 11};
  const std::vector<double> g = test::python_bvh_fk(path, frames, &log);
  ASSERT_EQ(g.size(), 3u * 26 * 3) << log;
  double worst = 0;
  for (size_t k = 0; k < frames.size(); ++k)
    for (int fj = 0; fj < 26; ++fj) {  // file order -> SMPL index by name
      int smpl = 0;
      while (smpl < 22 && m.joints[fj].name != smpl22_bvh_names()[smpl]) ++smpl;
      if (smpl == 22) continue;  // helper joint
      for (int a = 0; a < 3; ++a)
        worst = std::max(worst, std::fabs(g[(k * 26 + fj) * 3 + a] - p[(frames[k] * 22 + smpl) * 3 + a]));
    }
  EXPECT_LT(worst, 1e-5);
}

TEST(BvhWriter, ThirtyFpsFileIsResampledByLinearInterpolation) {
  // 4 frames at 30 fps span 0.1 s -> 20 fps frames at source positions 0, 1.5, 3.
  const std::vector<double> p = random_motion(4, 5);
  const BvhMotion m = parse_bvh(smpl22_to_bvh(p, 4, 30.0), "30fps.bvh");
  int64_t frames = 0;
  const std::vector<double> out = bvh_to_smpl22(m, 1.0, &frames);
  ASSERT_EQ(frames, 3);
  for (int c = 0; c < 66; ++c) {
    EXPECT_NEAR(out[c], p[c], 1e-5);
    EXPECT_NEAR(out[66 + c], 0.5 * (p[66 + c] + p[132 + c]), 1e-5);
    EXPECT_NEAR(out[132 + c], p[198 + c], 1e-5);
  }
}

TEST(BvhWriter, RejectsBadPositionsAndWritesNothing) {
  test::TempDir dir("bvhbad");
  std::vector<double> p = random_motion(3, 1);
  EXPECT_THROW(smpl22_to_bvh(p, 4, 20.0), Error);  // size mismatch
  EXPECT_THROW(smpl22_to_bvh(p, 3, 0.0), Error);   // fps
  std::vector<double> nan = p;
  nan[70] = std::nan("");
  EXPECT_THROW(smpl22_to_bvh(nan, 3, 20.0), Error);
  std::vector<double> zero = p;
  for (int a = 0; a < 3; ++a) zero[66 + 4 * 3 + a] = zero[66 + 1 * 3 + a];  // knee on hip
  try {
    write_bvh(dir / "z.bvh", zero, 3, 20.0);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    EXPECT_NE(std::string(e.what()).find("L_Knee"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("z.bvh"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(BvhWriter, CmuClipRoundTrip) {
  MG_REQUIRE_FIXTURES();
  // The mapped CMU clip has constant bone lengths but non-rigid branches (hips and spine
  // hang from separately rotating CMU joints): the helper joints keep it exact.
  const RawClip c = read_bvh_clip(test::fixture("bvh/cmu_131_01.bvh"));
  const BvhMotion m = parse_bvh(smpl22_to_bvh(c.positions, c.frames, 20.0), "cmu.bvh");
  int64_t frames = 0;
  const std::vector<double> back = bvh_to_smpl22(m, 0, &frames);
  ASSERT_EQ(frames, c.frames);
  EXPECT_LT(max_abs_diff(back, c.positions), 1e-4);
}

}  // namespace
}  // namespace mg
