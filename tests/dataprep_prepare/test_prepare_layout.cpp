// prepare on a small HumanML3D layout made from the real fixtures: joints input with
// mirroring, features input taken as-is, statistics from the files, and the layout
// and statistics checked by h5py/numpy oracles written from docs/formats.md#motionsh5 and
// docs/motion-representation.md#statistics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "dataprep/motion/features.h"
#include "dataprep/motion/mirror.h"
#include "dataprep/motion/skeleton.h"
#include "dataprep/npy/npy.h"
#include "tests/dataprep_prepare/prepare_fixture.h"

namespace mg {
namespace {

namespace fs = std::filesystem;

int index_of(const MotionsFile& m, const std::string& id) {
  auto it = std::find(m.ids.begin(), m.ids.end(), id);
  return it == m.ids.end() ? -1 : int(it - m.ids.begin());
}

std::vector<std::string> captions_of(const MotionsFile& m, int clip) {
  std::vector<std::string> out;
  for (size_t k = 0; k < m.caption_text.size(); ++k)
    if (m.caption_motion[k] == clip) out.push_back(m.caption_text[k]);
  return out;
}

// The features prepare must have written for a joints file: extraction of the file's
// joints (mirrored for an M id) with the HumanML3D target.
std::vector<float> expected_features(const std::string& npy, bool mirror) {
  NpyArray a = read_npy(npy);
  if (mirror) mirror_joints(a.data.data(), a.shape[0], int(a.shape[1]));
  return extract_features(a.data, a.shape[0], humanml3d_skeleton(), humanml3d_target_offsets()).features;
}

TEST(PrepareLayout, JointsWithMirrorCaptionsSplitsAndSpans) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir("prep");
  test::make_humanml3d_root(dir / "hml");
  PrepareOptions o = test::layout_options(dir / "hml", "joints");
  o.mirror = true;
  PrepareReport r = run_prepare(o, dir / "out/motions.h5", "data: {}\n");
  EXPECT_EQ(r.clips, 4);
  EXPECT_EQ(r.skipped, 0);
  EXPECT_EQ(r.dropped_captions, 2);  // the 10-row segment of 012314 and of M012314
  MotionsFile m = read_motions(dir / "out/motions.h5");
  EXPECT_EQ(m.ids, (std::vector<std::string>{"000000", "012314", "M000000", "M012314"}));
  EXPECT_EQ(m.dataset, "humanml3d");
  EXPECT_EQ(m.fps, 20);
  EXPECT_EQ(m.rows(0), 115);  // 116 joint frames -> 115 rows
  EXPECT_EQ(m.rows(1), 169);
  EXPECT_EQ(m.config_yaml, "data: {}\n");
  const std::string joints = dir / "hml/joints/";
  for (auto [id, file, mirror] : {std::tuple{"000000", "000000", false}, {"012314", "012314", false},
                                  {"M000000", "000000", true}, {"M012314", "012314", true}}) {
    int i = index_of(m, id);
    std::vector<float> want = expected_features(joints + file + ".npy", mirror);
    ASSERT_EQ(int64_t(want.size()), m.rows(i) * 263) << id;
    EXPECT_TRUE(std::equal(want.begin(), want.end(), m.clip_features(i))) << id;
  }
  // Splits: each twin in its base's split.
  EXPECT_EQ(m.splits["train"], (std::vector<int32_t>{1, 3}));
  EXPECT_EQ(m.splits["val"], (std::vector<int32_t>{0, 2}));
  EXPECT_TRUE(m.splits["test"].empty());
  // Captions: 4 real ones of 000000; 012314 keeps the whole-clip line and the 80-row
  // segment with its span; the mirror copies swap left/right.
  EXPECT_EQ(captions_of(m, 0).size(), 4u);
  EXPECT_EQ(captions_of(m, 2)[0], "a man kicks something or someone with his right leg.");
  EXPECT_EQ(captions_of(m, 3)[0], "a person serves a tennis ball with the left hand.");
  auto seg = std::find(m.caption_text.begin(), m.caption_text.end(), "the person tosses the ball.");
  ASSERT_NE(seg, m.caption_text.end());
  size_t k = size_t(seg - m.caption_text.begin());
  EXPECT_EQ(m.caption_start[k], 1.0);
  EXPECT_EQ(m.caption_end[k], 5.0);
  EXPECT_EQ(m.caption_tokens[k], "the/DET person/NOUN toss/VERB");
  // Inputs recorded: split lists by content, folders by listing.
  EXPECT_EQ(m.inputs_sha256.size(), 5u);
  EXPECT_EQ(m.inputs_sha256[o.root + "/joints"].rfind("dir:", 0), 0u);
  EXPECT_EQ(m.inputs_sha256[o.root + "/train.txt"].size(), 64u);
}

// Statistics against a numpy oracle written from docs/motion-representation.md#dataset-convention /
// #meta-convention.
TEST(PrepareLayout, StatisticsMatchNumpyOracle) {
  MG_REQUIRE_FIXTURES();
  MG_REQUIRE_PYTHON("numpy,h5py");
  test::TempDir dir("prep");
  test::make_humanml3d_root(dir / "hml");
  PrepareOptions o = test::layout_options(dir / "hml", "features");
  o.stats = "meta";
  run_prepare(o, dir / "motions.h5");
  test::CommandResult py = test::run_python(R"(
import h5py, numpy as np
f = h5py.File(')" + (dir / "motions.h5") + R"(', 'r')
X = f['features'][:].astype(np.float64)
mean = X.mean(0); std = X.std(0)
J = 22
g = [0, 1, 3, 4, 4 + 3*(J-1), 4 + 9*(J-1), 4 + 9*(J-1) + 3*J, 12*J - 1]  # 7 groups (#feature-layout)
for a, b in zip(g[:-1], g[1:]): std[a:b] = std[a:b].mean()
meta = std.copy(); meta[0:4] /= 25; meta[g[6]:] /= 25
assert np.allclose(f['mean_dataset'][:], mean, rtol=1e-6, atol=1e-7), abs(f['mean_dataset'][:] - mean).max()
assert np.allclose(f['std_dataset'][:], std, rtol=1e-6), abs(f['std_dataset'][:] - std).max()
assert np.allclose(f['std_meta'][:], meta, rtol=1e-6)
assert np.array_equal(f['mean_meta'][:], f['mean_dataset'][:])
assert f.attrs['stats'] == 'meta' and np.array_equal(f['std'][:], f['std_meta'][:])
print('ok')
)");
  EXPECT_EQ(py.exit_code, 0) << py.output;
}

TEST(PrepareLayout, FeaturesInputIsTakenAsIsFromF4AndF8) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir("prep");
  test::make_humanml3d_root(dir / "hml");
  PrepareOptions o = test::layout_options(dir / "hml", "features");
  o.mean_file = test::fixture("humanml3d/Mean.npy");
  o.std_file = test::fixture("humanml3d/Std.npy");
  run_prepare(o, dir / "motions.h5");
  MotionsFile m = read_motions(dir / "motions.h5");
  ASSERT_EQ(m.ids, (std::vector<std::string>{"000000", "012314"}));
  std::vector<float> f8 = read_npy_f32(test::fixture("humanml3d_early_2022/new_joint_vecs/000000.npy"));
  std::vector<float> f4 = read_npy_f32(test::fixture("humanml3d/new_joint_vecs/012314.npy"));
  EXPECT_EQ(m.rows(0), 116);
  EXPECT_EQ(m.rows(1), 170);
  EXPECT_TRUE(std::equal(f8.begin(), f8.end(), m.clip_features(0)));
  EXPECT_TRUE(std::equal(f4.begin(), f4.end(), m.clip_features(1)));
  EXPECT_EQ(m.stats, "file");
  EXPECT_EQ(m.mean, read_npy_f32(o.mean_file));
  EXPECT_EQ(m.std, read_npy_f32(o.std_file));
  EXPECT_EQ(m.inputs_sha256.at(o.mean_file),
            "26e136555dab04c94a129d446c26e6b9939cbf045fbf77bcf5462c1fb5a2001c");  // PROVENANCE.md
}

// HumanML3D features input with the real C-04 relation through `motiongpt export`:
// exported joints of 012314 equal new_joints/012314.npy to 1e-5.
TEST(PrepareLayout, ExportJointsThroughTheCliMatchesNewJoints) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir("prep");
  test::make_humanml3d_root(dir / "hml");
  test::CommandResult r = test::prepare_cli(dir.path(), "  source: humanml3d\n  root: " + (dir / "hml") +
                                                           "\n  input: features\n");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string cfg = dir / "config.yaml";
  test::CommandResult e = test::run_command(test::motiongpt_bin() + " export --config " + cfg +
                                            " --id 012314 --out " + (dir / "j.npy"));
  ASSERT_EQ(e.exit_code, 0) << e.output;
  std::vector<int64_t> shape;
  std::vector<float> got = read_npy_f32(dir / "j.npy", &shape);
  EXPECT_EQ(shape, (std::vector<int64_t>{170, 22, 3}));
  std::vector<float> want = read_npy_f32(test::fixture("humanml3d/new_joints/012314.npy"));
  ASSERT_EQ(got.size(), want.size());
  float worst = 0;
  for (size_t i = 0; i < got.size(); ++i) worst = std::max(worst, std::fabs(got[i] - want[i]));
  EXPECT_LT(worst, 1e-5f);
  test::CommandResult f = test::run_command(test::motiongpt_bin() + " export --config " + cfg +
                                            " --id 000000 --what features --out " + (dir / "f.npy"));
  ASSERT_EQ(f.exit_code, 0) << f.output;
  EXPECT_EQ(read_npy_f32(dir / "f.npy", &shape),
            read_npy_f32(test::fixture("humanml3d_early_2022/new_joint_vecs/000000.npy")));
  EXPECT_EQ(shape, (std::vector<int64_t>{116, 263}));
  test::CommandResult bad = test::run_command(test::motiongpt_bin() + " export --config " + cfg +
                                              " --id 999999 --out " + (dir / "x.npy"));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("no clip '999999'"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir / "x.npy"));
}

}  // namespace
}  // namespace mg
