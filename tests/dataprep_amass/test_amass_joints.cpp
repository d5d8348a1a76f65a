// AMASS sequence -> joints against the NumPy reference: stored and deflated archives,
// frame rates that are and are not multiples of 20, every gender.
#include <gtest/gtest.h>

#include "core/error.h"
#include "dataprep/amass/amass_sequence.h"
#include "dataprep/amass/body_model.h"
#include "dataprep/amass/kinematics.h"
#include "dataprep/npy/npy.h"
#include "tests/dataprep_amass/amass_test_util.h"

namespace mg {
namespace {

TEST(AmassJoints, MatchTheNumPyReference) {
  MG_REQUIRE_FIXTURES();
  MG_REQUIRE_PYTHON("numpy");
  test::TempDir dir("amass");
  ASSERT_TRUE(test::make_body_model(dir / "male.npz", 3));
  const BodyModel m = load_body_model(dir / "male.npz");
  EXPECT_EQ(m.joints, 52);
  EXPECT_EQ(m.shape_dims, 16);
  EXPECT_EQ(m.parents[15], 12);
  EXPECT_EQ(m.parents[37], 21);
  struct Case {
    int frames;
    double fps;
    const char* gender;
    bool compressed;
    int64_t step;
  };
  AmassSequence s;
  for (const Case& c : {Case{241, 120, "male", false, 6}, Case{130, 50, "female", true, 2},
                        Case{7, 20, "neutral", false, 1}, Case{97, 59.94, "male", true, 2}}) {
    const std::string seq = dir / "s.npz", want = dir / "j.npy";
    ASSERT_TRUE(test::amass_reference("sequence " + seq + " --frames " + std::to_string(c.frames) + " --fps " +
                                      std::to_string(c.fps) + " --gender " + c.gender +
                                      (c.compressed ? " --compressed" : "")));
    ASSERT_TRUE(test::amass_reference("joints " + dir / "male.npz " + seq + " " + want));
    read_amass_sequence(seq, s);  // one AmassSequence for all cases: its buffers are reused
    EXPECT_EQ(s.gender, c.gender);
    EXPECT_EQ(amass_frame_step(s), c.step);
    int64_t frames = 0;
    const std::vector<double> got = amass_joints(s, m, 52, 2, &frames);
    const NpyArray ref = read_npy(want);
    ASSERT_EQ(ref.shape, (std::vector<int64_t>{(c.frames + c.step - 1) / c.step, 52, 3}));
    EXPECT_EQ(frames, ref.shape[0]);
    EXPECT_LT(test::max_abs_diff(got, ref.data), 1e-9) << c.fps << " fps";
    // The body joints alone are the first 22 of the 52.
    const std::vector<double> body = amass_joints(s, m, 22, 1, &frames);
    std::vector<double> first22;
    for (int64_t t = 0; t < frames; ++t)
      first22.insert(first22.end(), got.begin() + t * 156, got.begin() + t * 156 + 66);
    EXPECT_EQ(body, first22);
  }
}

TEST(AmassJoints, RodriguesOfKnownRotations) {
  double R[9];
  const double quarter_z[3] = {0, 0, M_PI / 2};
  rodrigues(quarter_z, R);  // x -> y
  const double want[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(R[i], want[i], 1e-15) << i;
  const double zero[3] = {0, 0, 0};
  rodrigues(zero, R);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(R[i], i % 4 == 0 ? 1.0 : 0.0);
  const double half_x[3] = {M_PI, 0, 0};  // y -> -y, z -> -z
  rodrigues(half_x, R);
  EXPECT_NEAR(R[4], -1, 1e-15);
  EXPECT_NEAR(R[8], -1, 1e-15);
}

TEST(AmassJoints, ShapedRestJointsUseTheFirstTenBetas) {
  MG_REQUIRE_FIXTURES();
  MG_REQUIRE_PYTHON("numpy");
  test::TempDir dir("amass");
  ASSERT_TRUE(test::make_body_model(dir / "m.npz", 4));
  const BodyModel m = load_body_model(dir / "m.npz");
  std::vector<double> betas(16, 0.0);
  const std::vector<double> base = shaped_rest_joints(m, betas);
  for (int b = 10; b < 16; ++b) betas[size_t(b)] = 3.0;  // beyond the 10: no effect
  EXPECT_EQ(shaped_rest_joints(m, betas), base);
  betas[0] = 1.0;
  const std::vector<double> moved = shaped_rest_joints(m, betas);
  // Joint 0 moves by J_regressor[0] . shapedirs[:, :, 0].
  double want = base[0];
  for (int v = 0; v < m.vertices; ++v) want += m.j_regressor[size_t(v)] * m.shapedirs[size_t(v) * 3 * 16];
  EXPECT_NEAR(moved[0], want, 1e-12);
}

}  // namespace
}  // namespace mg
