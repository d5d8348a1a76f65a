// The KIT-ML layout: 251-dim features, 12.5 fps, 21 joints, captions from the real TMR
// annotation file, and the KIT minimum of 24 rows.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "dataprep/npy/npy.h"
#include "tests/dataprep_prepare/prepare_fixture.h"

namespace mg {
namespace {

namespace fs = std::filesystem;

// (rows, 251) features that vary in every column (no zero-spread statistics group).
void write_kit_features(const std::string& path, int64_t rows, int seed) {
  std::vector<float> f(size_t(rows * 251));
  for (int64_t r = 0; r < rows; ++r)
    for (int d = 0; d < 251; ++d) f[size_t(r * 251 + d)] = float(std::sin(0.37 * r + 1.3 * d + seed));
  write_npy_f32(path, f.data(), {rows, 251});
}

TEST(PrepareKit, FeaturesWithTmrAnnotations) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir("prepkit");
  const std::string root = dir / "kit";
  fs::create_directories(root + "/new_joint_vecs");
  write_kit_features(root + "/new_joint_vecs/00001.npy", 47, 1);
  write_kit_features(root + "/new_joint_vecs/00002.npy", 66, 2);
  write_kit_features(root + "/new_joint_vecs/00003.npy", 23, 3);  // < 24 rows: skipped
  test::write_text(root + "/train.txt", "00001\n00003\n");
  test::write_text(root + "/val.txt", "00002\n");
  test::write_text(root + "/test.txt", "03950\n");  // no file: counted skip
  PrepareOptions o = test::layout_options(root, "features");
  o.source = "kit";
  o.annotations = test::fixture("kit/tmr_kitml_annotations.json");
  PrepareReport r = run_prepare(o, dir / "motions.h5");
  EXPECT_EQ(r.clips, 2);
  EXPECT_EQ(r.skipped, 2);
  MotionsFile m = read_motions(dir / "motions.h5");
  EXPECT_EQ(m.dataset, "kit");
  EXPECT_EQ(m.fps, 12.5);
  EXPECT_EQ(m.joints, 21);
  EXPECT_EQ(m.feature_dim, 251);
  EXPECT_EQ(m.ids, (std::vector<std::string>{"00001", "00002"}));
  EXPECT_EQ(m.caption_text.at(0), "A person is walking forwards.");
  EXPECT_EQ(m.caption_text.at(1), "A person walks 4 steps forward.");
  EXPECT_EQ(m.caption_start.at(0), 0.0);  // [0, duration] stored as the whole-clip marker
  EXPECT_EQ(m.caption_end.at(0), 0.0);
  EXPECT_EQ(m.splits.at("train"), (std::vector<int32_t>{0}));
  EXPECT_EQ(m.splits.at("val"), (std::vector<int32_t>{1}));
  EXPECT_EQ(m.inputs_sha256.at(o.annotations),
            "ddab07e544c43dea4988a884028b53120f35b626124cf415b79e792217868cc0");  // PROVENANCE.md
}

}  // namespace
}  // namespace mg
