// motions.h5: round trip, the checks of read_motions (format, version, shapes, indices),
// the index reader and the per-clip row reader, atomic writing, and the documented
// layout as h5py and h5dump see it.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "dataprep/h5/h5io.h"
#include "dataprep/h5/motions_file.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

namespace fs = std::filesystem;

// Two clips of 3 and 2 rows, D = 263 (J = 22), three captions, all three splits.
MotionsFile small_file() {
  MotionsFile m;
  m.dataset = "synthetic";
  m.ids = {"walk_0000", "Mwalk_0000"};
  m.offsets = {0, 3, 5};
  m.features.resize(5 * 263);
  for (size_t i = 0; i < m.features.size(); ++i) m.features[i] = float(i % 997) * 0.25f;
  for (auto* v : {&m.mean, &m.mean_dataset, &m.mean_meta}) v->assign(263, 0.5f);
  for (auto* v : {&m.std, &m.std_dataset}) v->assign(263, 2.0f);
  m.std_meta.assign(263, 0.08f);
  m.caption_text = {"a person walks forward.", "a person walks forward.", "then stops"};
  m.caption_tokens = {"a/DET person/NOUN walk/VERB forward/ADV", "", ""};
  m.caption_motion = {0, 1, 1};
  m.caption_start = {0, 0, 0.05};
  m.caption_end = {0, 0, 0.1};
  m.splits = {{"train", {0, 1}}, {"val", {}}, {"test", {}}};
  m.inputs_sha256 = {{"synthetic:seed=7", "ab12"}};
  m.config_yaml = "data:\n  source: synthetic\n";
  return m;
}

TEST(MotionsFile, RoundTrip) {
  test::TempDir dir("motions");
  MotionsFile m = small_file();
  write_motions(dir / "motions.h5", m);
  EXPECT_TRUE(test::partial_leftovers(dir / "motions.h5").empty());
  MotionsFile r = read_motions(dir / "motions.h5");
  EXPECT_EQ(r.dataset, "synthetic");
  EXPECT_EQ(r.joints, 22);
  EXPECT_EQ(r.feature_dim, 263);
  EXPECT_EQ(r.ids, m.ids);
  EXPECT_EQ(r.offsets, m.offsets);
  EXPECT_EQ(r.features, m.features);
  EXPECT_EQ(r.std_meta, m.std_meta);
  EXPECT_EQ(r.caption_text, m.caption_text);
  EXPECT_EQ(r.caption_tokens, m.caption_tokens);
  EXPECT_EQ(r.caption_motion, m.caption_motion);
  EXPECT_EQ(r.caption_start, m.caption_start);
  EXPECT_EQ(r.caption_end, m.caption_end);
  EXPECT_EQ(r.splits, m.splits);
  EXPECT_EQ(r.inputs_sha256, m.inputs_sha256);
  EXPECT_EQ(r.config_yaml, m.config_yaml);
  EXPECT_EQ(r.rows(1), 2);
  EXPECT_EQ(r.clip_features(1)[0], m.features[3 * 263]);
}

TEST(MotionsFile, InconsistentWriteLeavesNoFile) {
  test::TempDir dir("motions");
  MotionsFile m = small_file();
  m.offsets = {0, 3, 6};  // one row more than the features hold
  EXPECT_THROW(write_motions(dir / "motions.h5", m), Error);
  EXPECT_FALSE(fs::exists(dir / "motions.h5"));
  EXPECT_TRUE(test::partial_leftovers(dir / "motions.h5").empty());
}

// Writes small_file() through H5File with one change made by `edit` (a damaged file).
template <typename Edit>
std::string damaged(const test::TempDir& dir, Edit edit) {
  const std::string path = dir / "motions.h5";
  write_motions(path, small_file());
  MotionsFile m = small_file();
  H5File f = H5File::create(path + ".tmp", "motions.h5");
  edit(f, m);
  f.close();
  fs::rename(path + ".tmp", path);
  return path;
}

void write_all(H5File& f, const MotionsFile& m, const std::string& skip = "") {
  auto want = [&](const std::string& k) { return k != skip; };
  if (want("@format")) f.set_attr("/", "format", "motiongpt.motions");
  if (want("@version")) f.set_attr("/", "version", 1);
  f.set_attr("/", "dataset", m.dataset);
  f.set_attr("/", "fps", 20.0);
  f.set_attr("/", "joints", 22);
  f.set_attr("/", "feature_dim", 263);
  f.set_attr("/", "stats", "dataset");
  f.set_attr("/", "inputs_sha256", "{}");
  f.set_attr("/", "config", "");
  f.write_strings("/ids", m.ids);
  if (want("/features")) f.write("/features", m.features, {5, 263});
  if (want("/offsets")) f.write("/offsets", m.offsets);
  for (const char* s : {"/mean", "/std", "/mean_dataset", "/std_dataset", "/mean_meta", "/std_meta"})
    f.write(s, m.mean);
  f.write_strings("/captions/text", m.caption_text);
  f.write_strings("/captions/tokens", m.caption_tokens);
  if (want("/captions/motion")) f.write("/captions/motion", m.caption_motion);
  f.write("/captions/start", m.caption_start);
  f.write("/captions/end", m.caption_end);
  for (const auto& [name, idx] : m.splits)
    if (want("/splits/" + name)) f.write("/splits/" + name, idx);
}

std::string read_error(const std::string& path) {
  try {
    read_motions(path);
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    return e.what();
  }
  return "(no error)";
}

TEST(MotionsFile, ReadRejectsDamagedFiles) {
  test::TempDir dir("motions");
  auto expect = [&](const std::string& path, const std::string& text) {
    std::string msg = read_error(path);
    EXPECT_NE(msg.find(text), std::string::npos) << msg;
  };
  expect(damaged(dir, [](H5File& f, MotionsFile& m) {
           write_all(f, m, "@format");
           f.set_attr("/", "format", "motiongpt.codes");
         }),
         "motions.h5: @format: expected \"motiongpt.motions\", got \"motiongpt.codes\"");
  expect(damaged(dir, [](H5File& f, MotionsFile& m) {
           write_all(f, m, "@version");
           f.set_attr("/", "version", 7);
         }),
         "motions.h5: @version: expected 1, got 7");
  expect(damaged(dir, [](H5File& f, MotionsFile& m) {
           write_all(f, m, "/offsets");
           f.write("/offsets", std::vector<int64_t>{0, 3});
         }),
         "motions.h5: /offsets: has 2 rows, expected ids+1 = 3");
  expect(damaged(dir, [](H5File& f, MotionsFile& m) {
           write_all(f, m, "/offsets");
           f.write("/offsets", std::vector<int64_t>{0, 4, 3});
         }),
         "motions.h5: /offsets: row 2: decreases");
  expect(damaged(dir, [](H5File& f, MotionsFile& m) {
           write_all(f, m, "/features");
           f.write("/features", std::vector<float>(4 * 263), {4, 263});
         }),
         "motions.h5: /features: has 4 rows, expected offsets[N] = 5");
  expect(damaged(dir, [](H5File& f, MotionsFile& m) {
           write_all(f, m, "/captions/motion");
           f.write("/captions/motion", std::vector<int32_t>{0, 1, 2});
         }),
         "motions.h5: /captions/motion: row 2: index 2 outside [0, ids = 2)");
  expect(damaged(dir, [](H5File& f, MotionsFile& m) { write_all(f, m, "/splits/test"); }),
         "motions.h5: /splits/test: missing dataset");
}

// The index is read_motions without the features; the row reader gives each clip's rows
// as read_motions has them, and refuses rows outside a clip; a /features of another
// shape is refused by both, naming it.
TEST(MotionsFile, IndexAndRowReaderAgreeWithTheWholeRead) {
  test::TempDir dir("motions");
  write_motions(dir / "motions.h5", small_file());
  const MotionsFile whole = read_motions(dir / "motions.h5");
  const MotionsFile index = read_motions_index(dir / "motions.h5");
  EXPECT_TRUE(index.features.empty());
  EXPECT_EQ(index.ids, whole.ids);
  EXPECT_EQ(index.offsets, whole.offsets);
  EXPECT_EQ(index.mean, whole.mean);
  EXPECT_EQ(index.std, whole.std);
  EXPECT_EQ(index.caption_text, whole.caption_text);
  EXPECT_EQ(index.splits, whole.splits);
  const MotionRowsReader rows(dir / "motions.h5", index);
  for (int64_t c = 0; c < whole.clips(); ++c) {
    const float* f = whole.clip_features(c);
    EXPECT_EQ(rows.clip(c), std::vector<float>(f, f + whole.rows(c) * 263)) << c;
  }
  EXPECT_EQ(rows.rows(0, 1, 2), std::vector<float>(whole.clip_features(0) + 263, whole.clip_features(0) + 3 * 263));
  EXPECT_THROW(rows.rows(1, 1, 2), Error);  // clip 1 has 2 rows
  EXPECT_THROW(rows.clip(2), Error);

  const std::string bad = damaged(dir, [](H5File& f, MotionsFile& m) {
    write_all(f, m, "/features");
    f.write("/features", std::vector<float>(4 * 263), {4, 263});
  });
  for (int reader = 0; reader < 2; ++reader) {
    try {
      if (reader == 0) read_motions_index(bad);
      else MotionRowsReader(bad, index);
      ADD_FAILURE() << "accepted 4 feature rows for offsets[N] = 5";
    } catch (const Error& e) {
      EXPECT_EQ(e.exit_code(), 2);
      EXPECT_NE(std::string(e.what()).find("motions.h5: /features: expected (5, 263)"), std::string::npos) << e.what();
    }
  }
}

// The documented layout, read by h5py (an independent reader) and listed by h5dump.
TEST(MotionsFile, LayoutAsH5pyAndH5dumpSeeIt) {
  MG_REQUIRE_PYTHON("numpy,h5py");
  test::TempDir dir("motions");
  const std::string path = dir / "motions.h5";
  write_motions(path, small_file());
  test::CommandResult py = test::run_python(R"(
import h5py, json, numpy as np
f = h5py.File(')" + path + R"(', 'r')
a = f.attrs
assert a['format'] == 'motiongpt.motions' and int(a['version']) == 1, dict(a)
assert a['dataset'] == 'synthetic' and float(a['fps']) == 20.0
assert int(a['joints']) == 22 and int(a['feature_dim']) == 263 and a['stats'] == 'dataset'
assert json.loads(a['inputs_sha256']) == {'synthetic:seed=7': 'ab12'}
ids = [s.decode() for s in f['ids'][:]]
assert ids == ['walk_0000', 'Mwalk_0000'], ids
X = f['features']
assert X.shape == (5, 263) and X.dtype == np.float32, (X.shape, X.dtype)
assert f['offsets'].dtype == np.int64 and list(f['offsets'][:]) == [0, 3, 5]
exp = (np.arange(5 * 263) % 997).astype(np.float32).reshape(5, 263) * np.float32(0.25)
assert np.array_equal(X[:], exp)
for k in ['mean', 'std', 'mean_dataset', 'std_dataset', 'mean_meta', 'std_meta']:
    assert f[k].shape == (263,) and f[k].dtype == np.float32, k
assert np.allclose(f['std_meta'][:], 0.08)
c = f['captions']
assert [s.decode() for s in c['text'][:]][2] == 'then stops'
assert c['motion'].dtype == np.int32 and list(c['motion'][:]) == [0, 1, 1]
assert c['start'].dtype == np.float64 and list(c['end'][:]) == [0.0, 0.0, 0.1]
assert sorted(f['splits'].keys()) == ['test', 'train', 'val']
assert f['splits/train'].dtype == np.int32 and list(f['splits/train'][:]) == [0, 1]
assert f['splits/val'].shape == (0,)
print('ok')
)");
  EXPECT_EQ(py.exit_code, 0) << py.output;
  test::CommandResult dump = test::run_command("h5dump -H '" + path + "'");
  ASSERT_EQ(dump.exit_code, 0) << dump.output;
  for (const char* s : {"DATASET \"features\"", "H5T_IEEE_F32LE", "DATASPACE  SIMPLE { ( 5, 263 ) / ( 5, 263 ) }",
                        "DATASET \"offsets\"", "H5T_STD_I64LE", "GROUP \"captions\"", "GROUP \"splits\"",
                        "ATTRIBUTE \"format\"", "CSET H5T_CSET_UTF8"})
    EXPECT_NE(dump.output.find(s), std::string::npos) << s << "\n" << dump.output;
}

}  // namespace
}  // namespace mg
