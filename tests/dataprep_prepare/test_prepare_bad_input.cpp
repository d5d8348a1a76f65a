// Bad input to prepare, one case each: a clear error naming the file (and field/row)
// with exit code 2 and no motions.h5, or — where the dataset convention is to skip — a
// counted warning and a file with the rest.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/atomic_file.h"
#include "dataprep/npy/npy.h"
#include "tests/dataprep_prepare/prepare_fixture.h"

namespace mg {
namespace {

namespace fs = std::filesystem;

#define EXPECT_CONTAINS(hay, needle) EXPECT_NE(std::string(hay).find(needle), std::string::npos) << (hay)

// A layout whose joints/000000.npy is replaced by `bytes` (or edited by `edit`).
struct BadLayout {
  test::TempDir dir{"prepbad"};
  std::string root = dir / "hml", out = dir / "motions.h5";
  BadLayout() { test::make_humanml3d_root(root); }
  std::string joints(const std::string& id) const { return root + "/joints/" + id + ".npy"; }
  // Replaces the first occurrence of `from` in a file by `to` (same length: the header
  // keeps its size).
  void patch(const std::string& path, const std::string& from, const std::string& to) const {
    std::string b = read_file(path);
    size_t at = b.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    b.replace(at, from.size(), to);
    test::write_text(path, b);
  }
  std::string fatal(const PrepareOptions& o) const {
    std::string e = test::prepare_error(o, out);
    EXPECT_FALSE(e.empty()) << "prepare succeeded";
    EXPECT_FALSE(fs::exists(out)) << "a motions.h5 was written";
    EXPECT_TRUE(test::partial_leftovers(out).empty());
    return e;
  }
  PrepareOptions opts(const std::string& input = "joints") const { return test::layout_options(root, input); }
};

TEST(PrepareBadInput, TruncatedNpyHeader) {
  MG_REQUIRE_FIXTURES();
  BadLayout L;
  test::write_text(L.joints("000000"), read_file(L.joints("000000")).substr(0, 40));
  std::string e = L.fatal(L.opts());
  EXPECT_CONTAINS(e, "joints/000000.npy");
  EXPECT_CONTAINS(e, "header");
}

TEST(PrepareBadInput, GarbledNpyHeader) {
  MG_REQUIRE_FIXTURES();
  BadLayout L;
  L.patch(L.joints("000000"), "'descr'", "'dscr!'");
  EXPECT_CONTAINS(L.fatal(L.opts()), "joints/000000.npy");
}

TEST(PrepareBadInput, BigEndianArray) {
  MG_REQUIRE_FIXTURES();
  BadLayout L;
  L.patch(L.joints("012314"), "'<f4'", "'>f4'");
  std::string e = L.fatal(L.opts());
  EXPECT_CONTAINS(e, "joints/012314.npy");
  EXPECT_CONTAINS(e, "big-endian");
}

TEST(PrepareBadInput, FortranOrderArray) {
  MG_REQUIRE_FIXTURES();
  BadLayout L;
  L.patch(L.root + "/new_joint_vecs/012314.npy", "False", "True ");
  std::string e = L.fatal(L.opts("features"));
  EXPECT_CONTAINS(e, "new_joint_vecs/012314.npy: fortran_order");
}

TEST(PrepareBadInput, WrongJointCount) {
  MG_REQUIRE_FIXTURES();
  BadLayout L;
  std::vector<float> j(60 * 21 * 3, 0.5f);
  write_npy_f32(L.joints("000000"), j.data(), {60, 21, 3});
  std::string e = L.fatal(L.opts());
  EXPECT_CONTAINS(e, "joints/000000.npy: shape: has 21 joints per frame, expected (T, 22, 3)");
}

TEST(PrepareBadInput, WrongFeatureWidth) {
  MG_REQUIRE_FIXTURES();
  BadLayout L;
  std::vector<float> f(60 * 251, 0.5f);
  write_npy_f32(L.root + "/new_joint_vecs/000000.npy", f.data(), {60, 251});
  EXPECT_CONTAINS(L.fatal(L.opts("features")), "new_joint_vecs/000000.npy: shape: shape is not (R, 263)");
}

TEST(PrepareBadInput, IntegerJointsAreRefusedNamingTheDtype) {
  MG_REQUIRE_FIXTURES();
  BadLayout L;
  std::vector<int64_t> shape;
  std::vector<float> j = read_npy_f32(L.joints("000000"), &shape);
  std::vector<int64_t> mm(j.size());  // millimetres as integers: read as metres, 1000x too big
  for (size_t i = 0; i < j.size(); ++i) mm[i] = int64_t(std::lround(j[i] * 1000));
  write_npy_i64(L.joints("000000"), mm.data(), shape);
  std::string e = L.fatal(L.opts());
  EXPECT_CONTAINS(e, "joints/000000.npy: dtype: joint positions (metres) must be float32 or float64, got dtype <i8");
}

TEST(PrepareBadInput, CaptionThatIsNotUtf8IsRefusedNamingFileAndLine) {
  MG_REQUIRE_FIXTURES();
  BadLayout L;
  test::write_text(L.root + "/texts/012314.txt",
                   "a person walks.#a/DET person/NOUN#0.0#0.0\na person waves at the caf\xe9.#a/DET#0.0#0.0\n");
  std::string e = L.fatal(L.opts());
  EXPECT_CONTAINS(e, "texts/012314.txt: row 2: not valid UTF-8");
  EXPECT_CONTAINS(e, "caf\\xE9");  // quoted with the bad byte escaped
}

// What prepare writes as text, h5py reads back: UTF-8 captions beyond ASCII included.
TEST(PrepareBadInput, Utf8CaptionsReadBackInH5py) {
  MG_REQUIRE_FIXTURES();
  MG_REQUIRE_PYTHON("h5py");
  BadLayout L;
  const std::string caption = "a person waves at the caf\xc3\xa9 \xe2\x80\x94 twice \xf0\x9f\x91\x8b";
  test::write_text(L.root + "/texts/012314.txt", caption + "#a/DET#0.0#0.0\n");
  run_prepare(L.opts(), L.out);
  test::CommandResult r = test::run_python(
      "import h5py\nf = h5py.File('" + L.out + "', 'r')\n"
      "t = [s.decode('utf-8') if isinstance(s, bytes) else s for s in f['captions/text'][:]]\n"
      "assert '" + caption + "' in t, t\nprint('ok')\n");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(PrepareBadInput, NanFramesAreACountedSkip) {
  MG_REQUIRE_FIXTURES();
  BadLayout L;
  std::vector<int64_t> shape;
  std::vector<float> j = read_npy_f32(L.joints("000000"), &shape);
  j[size_t(50 * 66 + 4)] = std::numeric_limits<float>::quiet_NaN();
  j[size_t(70 * 66)] = std::numeric_limits<float>::infinity();
  write_npy_f32(L.joints("000000"), j.data(), shape);
  PrepareReport r = run_prepare(L.opts(), L.out);
  EXPECT_EQ(r.clips, 1);
  EXPECT_EQ(r.skipped, 1);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_CONTAINS(r.warnings[0], "1 x NaN/Inf joint positions (e.g. " + L.joints("000000") + " (frame 50))");
  EXPECT_EQ(read_motions(L.out).ids, (std::vector<std::string>{"012314"}));
}

TEST(PrepareBadInput, ShortClipsAreACountedSkip) {
  MG_REQUIRE_FIXTURES();
  BadLayout L;
  PrepareOptions o = L.opts();
  o.min_len = 120;  // 000000 has 115 rows
  PrepareReport r = run_prepare(o, L.out);
  EXPECT_EQ(r.clips, 1);
  EXPECT_CONTAINS(r.warnings.at(0), "1 x shorter than data.min_len rows (e.g. 000000 (115 rows))");
  o.max_len = 150;  // and 012314 has 169 rows: nothing left
  std::string e = test::prepare_error(o, L.dir / "none.h5");
  EXPECT_CONTAINS(e, "no clip left to write");
  EXPECT_FALSE(fs::exists(L.dir / "none.h5"));
}

TEST(PrepareBadInput, CaptionLineWithMissingFields) {
  MG_REQUIRE_FIXTURES();
  BadLayout L;
  test::write_text(L.root + "/texts/012314.txt", "a person serves.#a/DET#0.0#0.0\na person serves.#0.0\n");
  std::string e = L.fatal(L.opts());
  EXPECT_CONTAINS(e, "texts/012314.txt: row 2: expected 4 '#'-separated fields");
}

TEST(PrepareBadInput, SplitIdWithoutMotionIsACountedSkip) {
  MG_REQUIRE_FIXTURES();
  BadLayout L;
  test::write_text(L.root + "/test.txt", "004242\n004243\n");
  PrepareReport r = run_prepare(L.opts(), L.out);
  EXPECT_EQ(r.clips, 2);
  EXPECT_EQ(r.skipped, 2);
  EXPECT_CONTAINS(r.warnings.at(0), "2 x listed in a split but no motion file");
  EXPECT_TRUE(read_motions(L.out).splits.at("test").empty());
}

TEST(PrepareBadInput, EmptyDirectory) {
  MG_REQUIRE_FIXTURES();
  BadLayout L;
  fs::remove_all(L.root + "/joints");
  fs::create_directory(L.root + "/joints");
  std::string e = L.fatal(L.opts());
  EXPECT_CONTAINS(e, "hml/joints: empty folder: no .npy files");
  test::TempDir empty("prepbad");
  EXPECT_CONTAINS(test::prepare_error(test::layout_options(empty.path(), "joints"), L.out),
                  "train.txt: missing split list");
}

TEST(PrepareBadInput, UnreadableEntries) {
  MG_REQUIRE_FIXTURES();
  {
    BadLayout L;  // tests run as root: a directory named x.npy is what root cannot read
    fs::remove(L.joints("000000"));
    fs::create_directory(L.joints("000000"));
    EXPECT_CONTAINS(L.fatal(L.opts()), "joints/000000.npy: cannot be read: is a directory");
  }
  {
    BadLayout L;
    fs::remove(L.root + "/texts/000000.txt");
    fs::create_symlink(L.root + "/texts/gone.txt", L.root + "/texts/000000.txt");
    EXPECT_CONTAINS(L.fatal(L.opts()), "texts/000000.txt");
  }
}

TEST(PrepareBadInput, OptionConflictsNameTheKey) {
  MG_REQUIRE_FIXTURES();
  BadLayout L;
  PrepareOptions o = L.opts("features");
  o.mirror = true;
  EXPECT_CONTAINS(L.fatal(o), "data.mirror: mirroring needs joints");
  o = L.opts();
  o.mean_file = test::fixture("humanml3d/Mean.npy");
  EXPECT_CONTAINS(L.fatal(o), "data.std_file: set both");
  o = L.opts();
  o.source = "kit";
  EXPECT_CONTAINS(L.fatal(o), "data.target_file: KIT-ML joints need a target skeleton frame");
  o = L.opts();
  o.mean_file = test::fixture("kit/Mean.npy");
  o.std_file = test::fixture("kit/Std.npy");
  EXPECT_CONTAINS(L.fatal(o), "kit/Mean.npy: shape: expected shape (263,)");
}

// The CLI: exit code 2, the file named on stderr, no motions.h5.
TEST(PrepareBadInput, ThroughTheCli) {
  MG_REQUIRE_FIXTURES();
  BadLayout L;
  L.patch(L.joints("012314"), "'<f4'", "'>f4'");
  test::CommandResult r = test::prepare_cli(L.dir.path(), "  source: humanml3d\n  root: " + L.root + "\n");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_CONTAINS(r.output, "joints/012314.npy");
  EXPECT_FALSE(fs::exists(L.dir / "motions.h5"));
  test::write_text(L.root + "/texts/000000.txt", "broken line\n");
  r = test::prepare_cli(L.dir.path(), "  source: humanml3d\n  root: " + L.root + "\n  input: features\n");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_CONTAINS(r.output, "texts/000000.txt: row 1");
  EXPECT_FALSE(fs::exists(L.dir / "motions.h5"));
  r = test::prepare_cli(L.dir.path(), "  source: humanml3d\n  root: " + L.root + "\n  thread: 2\n");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_CONTAINS(r.output, "threads");  // the nearest valid key
}

}  // namespace
}  // namespace mg
