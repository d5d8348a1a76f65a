// prepare from the synthetic generator and from BVH files: counts, splits, mirror
// copies, determinism across thread counts, the written layout as h5py and h5dump see
// it, and a malformed BVH.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "dataprep/motion/features.h"
#include "dataprep/motion/mirror.h"
#include "dataprep/synthetic/synthetic.h"
#include "tests/dataprep_prepare/prepare_fixture.h"

namespace mg {
namespace {

namespace fs = std::filesystem;

#define EXPECT_CONTAINS(hay, needle) EXPECT_NE(std::string(hay).find(needle), std::string::npos) << (hay)

PrepareOptions synthetic(int per_family, int threads) {
  PrepareOptions o;
  o.source = "synthetic";
  o.synthetic.clips_per_family = per_family;
  o.threads = threads;
  return o;
}

TEST(PrepareSynthetic, EveryClipWithSplitsAndSameBytesForAnyThreadCount) {
  test::TempDir dir("prepsyn");
  PrepareReport r1 = run_prepare(synthetic(3, 1), dir / "a.h5");
  PrepareReport r2 = run_prepare(synthetic(3, 2), dir / "b.h5");
  MotionsFile a = read_motions(dir / "a.h5"), b = read_motions(dir / "b.h5");
  SyntheticDataset d = generate_synthetic_dataset(synthetic(3, 1).synthetic);
  EXPECT_EQ(r1.clips + r1.skipped, int64_t(d.clips.size()));
  EXPECT_EQ(a.clips(), r1.clips);
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_EQ(a.features, b.features);
  EXPECT_EQ(a.std_dataset, b.std_dataset);
  EXPECT_EQ(a.dataset, "synthetic");
  EXPECT_EQ(a.feature_dim, 263);
  // Splits partition the kept clips, as the generator assigned them.
  size_t listed = 0;
  for (const auto& [name, idx] : a.splits) {
    listed += idx.size();
    for (int32_t i : idx) {
      const auto& want = d.splits.at(name);
      EXPECT_NE(std::find(want.begin(), want.end(), a.ids[size_t(i)]), want.end()) << a.ids[size_t(i)];
    }
  }
  EXPECT_EQ(listed, size_t(a.clips()));
  // Clip 0 is the extraction of the generator's clip with the same id.
  auto src = std::find_if(d.clips.begin(), d.clips.end(), [&](const RawClip& c) { return c.id == a.ids[0]; });
  ASSERT_NE(src, d.clips.end());
  std::vector<float> want =
      extract_features(src->positions, src->frames, humanml3d_skeleton(), humanml3d_target_offsets()).features;
  EXPECT_TRUE(std::equal(want.begin(), want.end(), a.clip_features(0)));
  std::set<int32_t> captioned(a.caption_motion.begin(), a.caption_motion.end());
  EXPECT_EQ(int64_t(captioned.size()), a.clips());  // every clip has captions
}

TEST(PrepareSynthetic, MirrorAddsTwinsInTheSameSplit) {
  test::TempDir dir("prepsyn");
  PrepareOptions o = synthetic(2, 2);
  o.mirror = true;
  run_prepare(o, dir / "m.h5");
  MotionsFile m = read_motions(dir / "m.h5");
  ASSERT_EQ(m.clips() % 2, 0);
  std::map<std::string, std::string> split_of;
  for (const auto& [name, idx] : m.splits)
    for (int32_t i : idx) split_of[m.ids[size_t(i)]] = name;
  int twins = 0;
  for (const std::string& id : m.ids)
    if (id[0] != 'M') {
      ASSERT_TRUE(split_of.count(mirrored_id(id))) << id;
      EXPECT_EQ(split_of[id], split_of[mirrored_id(id)]) << id;
      ++twins;
    }
  EXPECT_EQ(twins * 2, m.clips());
}

// The documented motions.h5 layout of a real prepare run, read by h5py and h5dump.
TEST(PrepareSynthetic, LayoutAsH5pyAndH5dumpSeeIt) {
  MG_REQUIRE_PYTHON("numpy,h5py");
  test::TempDir dir("prepsyn");
  run_prepare(synthetic(2, 2), dir / "motions.h5", "data:\n  source: synthetic\n");
  test::CommandResult py = test::run_python(R"(
import h5py, json, numpy as np
f = h5py.File(')" + (dir / "motions.h5") + R"(', 'r')
a = f.attrs
assert a['format'] == 'motiongpt.motions' and a['version'] == 1
assert a['dataset'] == 'synthetic' and a['fps'] == 20.0 and a['joints'] == 22 and a['feature_dim'] == 263
assert a['stats'] == 'dataset' and a['config'].startswith('data:')
json.loads(a['inputs_sha256'])
ids = [s.decode() for s in f['ids'][:]]
off = f['offsets'][:]
X = f['features']
assert off.dtype == np.int64 and off.shape == (len(ids) + 1,) and off[0] == 0 and (np.diff(off) > 0).all()
assert X.dtype == np.float32 and X.shape == (off[-1], 263) and np.isfinite(X[:]).all()
assert ((np.diff(off) >= 40) & (np.diff(off) < 200)).all()
for k in ['mean', 'std', 'mean_dataset', 'std_dataset', 'mean_meta', 'std_meta']:
    assert f[k].shape == (263,) and f[k].dtype == np.float32
assert np.array_equal(f['std'][:], f['std_dataset'][:]) and (f['std'][:] > 0).all()
c = f['captions']
n = c['text'].shape[0]
assert n >= len(ids) and all(c[k].shape == (n,) for k in ['tokens', 'motion', 'start', 'end'])
assert c['motion'].dtype == np.int32 and set(c['motion'][:]) == set(range(len(ids)))
s = np.concatenate([f['splits'][k][:] for k in ['train', 'val', 'test']])
assert f['splits/train'].dtype == np.int32 and sorted(s) == list(range(len(ids)))
print('ok')
)");
  EXPECT_EQ(py.exit_code, 0) << py.output;
  test::CommandResult dump = test::run_command("h5dump -H " + (dir / "motions.h5"));
  ASSERT_EQ(dump.exit_code, 0) << dump.output;
  for (const char* s : {"GROUP \"/\"", "ATTRIBUTE \"inputs_sha256\"", "DATASET \"features\"",
                        "H5T_IEEE_F32LE", "DATASET \"ids\"", "H5T_STRING", "GROUP \"captions\"",
                        "DATASET \"start\"", "H5T_IEEE_F64LE", "GROUP \"splits\"", "H5T_STD_I32LE"})
    EXPECT_CONTAINS(dump.output, s);
}

TEST(PrepareBvh, CmuClipsWithSideCaptions) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir("prepbvh");
  fs::create_directory(dir / "bvh");
  for (const char* f : {"cmu_131_01", "cmu_131_02", "cmu_131_03"})
    test::copy_file(test::fixture(std::string("bvh/") + f + ".bvh"), dir / "bvh" + "/" + f + ".bvh");
  test::write_text(dir / "caps.txt",
                   "cmu_131_01#a person starts walking and stops\n"
                   "cmu_131_02#a person walks forward then stops\n"
                   "cmu_131_03#a person hops and stops\n");
  PrepareOptions o;
  o.source = "bvh";
  o.bvh.dir = dir / "bvh";
  o.bvh.captions = dir / "caps.txt";
  PrepareReport r = run_prepare(o, dir / "motions.h5");
  // 994 / 1247 / 1102 frames at 120 fps -> 166 / 208 / 184 frames at 20 fps: the 207-row
  // clip is outside rows < 200 (a counted skip).
  EXPECT_EQ(r.clips, 2);
  EXPECT_EQ(r.skipped, 1);
  EXPECT_CONTAINS(r.warnings.at(0), "not shorter than data.max_len rows (e.g. cmu_131_02 (207 rows))");
  MotionsFile m = read_motions(dir / "motions.h5");
  EXPECT_EQ(m.ids, (std::vector<std::string>{"cmu_131_01", "cmu_131_03"}));
  EXPECT_EQ(m.rows(0), 165);
  EXPECT_EQ(m.dataset, "bvh");
  EXPECT_EQ(m.splits.at("train"), (std::vector<int32_t>{0, 1}));
  EXPECT_EQ(m.caption_text.at(1), "a person hops and stops");
  for (size_t i = 0; i < m.features.size(); ++i) ASSERT_TRUE(std::isfinite(m.features[i])) << i;
}

TEST(PrepareBvh, MalformedBvhIsFatal) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir("prepbvh");
  fs::create_directory(dir / "bvh");
  test::copy_file(test::fixture("bvh/cmu_131_01.bvh"), dir / "bvh/a.bvh");
  test::write_text(dir / "bvh/b.bvh", "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n");
  PrepareOptions o;
  o.source = "bvh";
  o.bvh.dir = dir / "bvh";
  std::string e = test::prepare_error(o, dir / "motions.h5");
  EXPECT_CONTAINS(e, "b.bvh");
  EXPECT_FALSE(fs::exists(dir / "motions.h5"));
  test::CommandResult cli = test::prepare_cli(dir.path(), "  source: bvh\n  bvh:\n    dir: " + (dir / "bvh") + "\n");
  EXPECT_EQ(cli.exit_code, 2) << cli.output;
  EXPECT_CONTAINS(cli.output, "b.bvh");
  EXPECT_FALSE(fs::exists(dir / "motions.h5"));
}

}  // namespace
}  // namespace mg
