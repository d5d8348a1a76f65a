// data.source: amass without index.csv (the user's own captures): clip ids from paths,
// and a capture rate that is not a multiple of 20 kept at its speed by interpolation,
// against NumPy (FK of every frame, then linear interpolation at k / 20 s).
#include <gtest/gtest.h>

#include <filesystem>

#include "dataprep/npy/npy.h"
#include "dataprep/prepare/prepare_source.h"
#include "tests/dataprep_amass/amass_test_util.h"

namespace mg {
namespace {

TEST(AmassFolder, InterpolationKeepsTheSpeedOfA50FpsCapture) {
  MG_REQUIRE_FIXTURES();
  MG_REQUIRE_PYTHON("numpy");
  test::TempDir dir("amass_folder");
  std::filesystem::create_directories(dir / "caps/day1");
  ASSERT_TRUE(test::make_body_model(dir / "male.npz", 1));
  ASSERT_TRUE(test::amass_reference("sequence " + dir / "caps/day1/take.npz --frames 131 --fps 50 --gender male"));
  ASSERT_TRUE(test::amass_reference("joints " + dir / "male.npz " + dir / "caps/day1/take.npz " + dir / "all.npy --step 1"));
  const auto r = test::run_python(
      "import numpy as np\nj = np.load('" + dir / "all.npy" + "')[:, :22]\n"
      "T = int(np.floor((len(j) - 1) / 50 * 20 + 1e-9)) + 1\nout = []\n"
      "for k in range(T):\n"
      "    s = k * 50 / 20\n    i0 = min(int(np.floor(s + 1e-9)), len(j) - 1)\n    i1 = min(i0 + 1, len(j) - 1)\n"
      "    w = min(max(s - i0, 0.0), 1.0)\n    out.append((1 - w) * j[i0] + w * j[i1])\n"
      "out = np.array(out)\nout[..., 0] *= -1\nnp.save('" + dir / "want.npy" + "', out)\n");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  PrepareOptions o;
  o.source = "amass";
  o.amass.dir = dir / "caps";
  o.amass.male_model = dir / "male.npz";
  o.amass.resample = "interpolate";
  const PreparedSource interpolated = load_amass_source(o);
  ASSERT_EQ(interpolated.raw.size(), 1u);
  const RawClip& c = interpolated.raw[0];
  EXPECT_EQ(c.id, "day1_take");
  EXPECT_EQ(c.frames, 53);  // 2.6 s at 20 fps, both ends included
  const NpyArray want = read_npy(dir / "want.npy");
  EXPECT_EQ(want.shape[0], 53);
  EXPECT_LT(test::max_abs_diff(c.positions, want.data), 1e-9);
  EXPECT_EQ(interpolated.splits.at("train"), (std::vector<std::string>{"day1_take"}));
  o.amass.resample = "stride";  // upstream: every 2nd frame, 66 frames (3.25 s at "20 fps")
  EXPECT_EQ(load_amass_source(o).raw[0].frames, 66);
}

}  // namespace
}  // namespace mg
