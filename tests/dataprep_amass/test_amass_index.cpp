// data.source: amass with index.csv — sources named like the real AMASS datasets (each
// lead-in rule), HumanAct12 joints, crops past the end and from the end, mirrors, a
// missing source — against upstream's crop step written in NumPy (amass_reference.py).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>

#include "core/error.h"
#include "dataprep/amass/humanml3d_index.h"
#include "dataprep/npy/npy.h"
#include "dataprep/h5/motions_file.h"
#include "dataprep/prepare/prepare.h"
#include "dataprep/prepare/prepare_source.h"
#include "tests/dataprep_amass/amass_test_util.h"

namespace fs = std::filesystem;

namespace mg {
namespace {

void write(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

// {source below pose_data/, fps, frames, gender}
struct Source {
  const char* rel;
  double fps;
  int frames;
  const char* gender;
};
const Source kSources[] = {
    {"KIT/3/kick_high_left02_poses", 100, 900, "male"},
    {"Eyes_Japan_Dataset/hamada/walk-16-push by hand_poses", 120, 2400, "female"},
    {"MPI_HDM05/bk/HDM_bk_01-01_01_120_poses", 120, 1800, "male"},
    {"TotalCapture/s1/acting1_poses", 60, 600, "female"},
    {"MPI_Limits/03099/op2_poses", 120, 900, "male"},
    {"Transitions_mocap/mazen_c3d/jump_poses", 120, 1200, "neutral"},
    {"CMU/80/80_43_poses", 120, 2100, "male"},
};

const char* kIndex =
    "source_path,start_frame,end_frame,new_name\n"
    "./pose_data/KIT/3/kick_high_left02_poses.npy,0,117,000000.npy\n"
    "./pose_data/humanact12/humanact12/P11G01R02F1812T1847A0402.npy,0,-1,000001.npy\n"
    "./pose_data/KIT/3/kick_high_left02_poses.npy,100,-20,000002.npy\n"
    "./pose_data/Eyes_Japan_Dataset/hamada/walk-16-push by hand_poses.npy,12,212,000003.npy\n"
    "./pose_data/MPI_HDM05/bk/HDM_bk_01-01_01_120_poses.npy,0,150,000004.npy\n"
    "./pose_data/TotalCapture/s1/acting1_poses.npy,30,5000,000005.npy\n"
    "./pose_data/MPI_Limits/03099/op2_poses.npy,5,85,000006.npy\n"
    "./pose_data/Transitions_mocap/mazen_c3d/jump_poses.npy,0,120,000007.npy\n"
    "./pose_data/CMU/80/80_43_poses.npy,91,291,000008.npy\n"
    "./pose_data/CMU/99/99_01_poses.npy,0,100,000009.npy\n"       // no such file
    "./pose_data/KIT/3/kick_high_left02_poses.npy,0,60,000010.npy\n";  // listed in no split

struct IndexSetup {
  test::TempDir dir{"amass_index"};
  PrepareOptions opts;
};

bool make_index_setup(IndexSetup& s) {
  const std::string amass = s.dir / "amass", root = s.dir / "HumanML3D", act = s.dir / "humanact12";
  if (!test::make_body_model(s.dir / "male.npz", 1) || !test::make_body_model(s.dir / "female.npz", 2)) return false;
  int seed = 10;
  for (const Source& src : kSources) {
    fs::create_directories(fs::path(amass + "/" + src.rel).parent_path());
    if (!test::amass_reference("sequence '" + amass + "/" + src.rel + ".npz' --frames " + std::to_string(src.frames) +
                               " --fps " + std::to_string(src.fps) + " --gender " + src.gender + " --seed " +
                               std::to_string(seed++)))
      return false;
  }
  fs::create_directories(act);
  const auto r = test::run_python("import numpy as np\nrng = np.random.default_rng(5)\n"
                                  "np.save('" + act + "/P11G01R02F1812T1847A0402.npy', "
                                  "rng.normal(0, 0.3, (57, 24, 3)) + [0, 1, 0])\n");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  write(s.dir / "index.csv", kIndex);
  // Splits list base ids and M ids; 000008 only as M, 000002 without its M.
  write(root + "/train.txt", "000000\nM000000\n000001\nM000001\n000002\n000003\nM000003\n");
  write(root + "/val.txt", "000004\nM000004\n000005\nM000005\n000009\nM000009\n");
  write(root + "/test.txt", "000006\nM000006\n000007\nM000007\nM000008\n");
  for (const char* id : {"000000", "000001", "000002", "000003", "000004", "000005", "000006", "000007", "000008"})
    write(root + "/texts/" + id + ".txt", std::string("a person moves to the left#a/DET#0.0#0.0\n"));
  write(root + "/texts/M000003.txt", "own mirror caption#x/X#0.0#0.0\n");
  s.opts.source = "amass";
  s.opts.root = root;
  s.opts.amass.dir = amass;
  s.opts.amass.index = s.dir / "index.csv";
  s.opts.amass.humanact12 = act;
  s.opts.amass.male_model = s.dir / "male.npz";
  s.opts.amass.female_model = s.dir / "female.npz";
  fs::create_directories(s.dir / "want");
  return test::amass_reference("humanml3d " + s.dir / "index.csv " + amass + " " + act + " " + s.dir / "male.npz " +
                               s.dir / "female.npz " + s.dir / "want");
}

TEST(AmassIndex, ClipsAreUpstreamsCropsAndMirrors) {
  MG_REQUIRE_FIXTURES();
  MG_REQUIRE_PYTHON("numpy");
  IndexSetup s;
  ASSERT_TRUE(make_index_setup(s));
  const PreparedSource src = load_amass_source(s.opts);
  std::map<std::string, const RawClip*> by_id;
  for (const RawClip& c : src.raw) by_id[c.id] = &c;
  const std::vector<std::string> want_ids = {"000000", "000001", "000002", "000003", "000004", "000005",
                                             "000006", "000007", "M000000", "M000001", "M000003", "M000004",
                                             "M000005", "M000006", "M000007", "M000008"};
  std::vector<std::string> got_ids;
  for (const auto& [id, c] : by_id) got_ids.push_back(id);
  EXPECT_EQ(got_ids, want_ids);
  for (const std::string& id : want_ids) {
    const NpyArray want = read_npy(s.dir / "want/" + id + ".npy");
    const RawClip& c = *by_id.at(id);
    ASSERT_EQ(c.joints, 22);
    EXPECT_EQ(c.frames, want.shape[0]) << id;
    EXPECT_LT(test::max_abs_diff(c.positions, want.data), 1e-9) << id;
  }
  // Lengths follow the lead-ins: 000003 is Eyes_Japan at 120 fps: 400 frames, less 60, [12, 212).
  EXPECT_EQ(by_id.at("000003")->frames, 200);
  EXPECT_EQ(by_id.at("000005")->frames, 200 - 20 - 30);  // TotalCapture 60 fps: 200, lead 20, end clamped
  EXPECT_EQ(by_id.at("000001")->frames, 57);            // HumanAct12: whole, end_frame -1 ignored
  // The missing source is counted once per id it would have given.
  EXPECT_EQ(src.skipped.count("source file missing"), 2);
  EXPECT_TRUE(src.skipped_ids.count("M000009"));
  // Captions: own file, or the base's mirrored (left -> right) for an M id without one.
  EXPECT_EQ(by_id.at("M000003")->captions.at(0).text, "own mirror caption");
  EXPECT_EQ(by_id.at("M000000")->captions.at(0).text, "a person moves to the right");
  EXPECT_EQ(src.splits.at("test").back(), "M000008");
}

TEST(AmassIndex, PrepareWritesTheClipsToMotionsH5) {
  MG_REQUIRE_FIXTURES();
  MG_REQUIRE_PYTHON("numpy");
  IndexSetup s;
  ASSERT_TRUE(make_index_setup(s));
  const PrepareReport r = run_prepare(s.opts, s.dir / "motions.h5");
  const MotionsFile m = read_motions(s.dir / "motions.h5");
  EXPECT_EQ(m.dataset, "amass");
  EXPECT_EQ(m.feature_dim, 263);
  // 16 clips made; every one has 40 <= rows < 200 here.
  EXPECT_EQ(r.clips, 16);
  EXPECT_EQ(m.clips(), 16);
  EXPECT_EQ(r.skipped, 2);  // 000009 and M000009: their source is missing
  EXPECT_EQ(m.splits.at("test").size(), 5u);
}

// What a config gets wrong is named by its key, before anything is read.
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), kExitBadInput);
    return e.what();
  }
  return "";
}

TEST(AmassIndex, ConfigMistakesNameTheKey) {
  MG_REQUIRE_FIXTURES();
  MG_REQUIRE_PYTHON("numpy");
  IndexSetup s;
  ASSERT_TRUE(make_index_setup(s));
  PrepareOptions o = s.opts;
  o.amass.dir = "";
  EXPECT_NE(error_of([&] { check_prepare_options(o); }).find("data.amass.dir"), std::string::npos);
  o.amass.dir = s.dir / "nowhere";
  EXPECT_NE(error_of([&] { check_prepare_options(o); }).find("no such folder"), std::string::npos);
  o = s.opts;
  o.root = "";
  EXPECT_NE(error_of([&] { check_prepare_options(o); }).find("data.root"), std::string::npos);
  o = s.opts;
  o.amass.captions = s.dir / "c.txt";
  EXPECT_NE(error_of([&] { check_prepare_options(o); }).find("data.amass.captions"), std::string::npos);
  o = s.opts;
  o.amass.resample = "interpolate";
  EXPECT_NE(error_of([&] { check_prepare_options(o); }).find("data.amass.resample"), std::string::npos);
  o = s.opts;
  o.amass.humanact12 = "";
  EXPECT_NE(error_of([&] { load_amass_source(o); }).find("data.amass.humanact12"), std::string::npos);
  o = s.opts;
  o.amass.female_model = "";  // female and neutral sequences need it
  EXPECT_NE(error_of([&] { load_amass_source(o); }).find("data.amass.female_model"), std::string::npos);
  // A HumanAct12 joint file with a NaN is refused naming it and the frame.
  const auto nan = test::run_python("import numpy as np\nnp.save('" + s.opts.amass.humanact12 +
                                    "/P11G01R02F1812T1847A0402.npy', np.full((57, 24, 3), np.nan))\n");
  ASSERT_EQ(nan.exit_code, 0) << nan.output;
  EXPECT_NE(error_of([&] { load_amass_source(s.opts); }).find("P11G01R02F1812T1847A0402.npy: data: NaN/Inf at frame 0"),
            std::string::npos);
}

TEST(AmassIndex, RowRules) {
  IndexRow r{"./pose_data/Eyes_Japan_Dataset/x/y_poses.npy", 12, 212, "000612", 2};
  EXPECT_EQ(index_lead_in(r), 60);
  EXPECT_EQ(index_frames(r, 400).begin, 72);
  EXPECT_EQ(index_frames(r, 400).end, 272);
  EXPECT_EQ(index_frames(r, 100).length(), 28);  // [12, 212) of the 40 after the lead-in
  EXPECT_EQ(index_frames(r, 50).length(), 0);    // shorter than the lead-in
  r.source_path = "./pose_data/Transitions_mocap/a/b_poses.npy";
  EXPECT_EQ(index_lead_in(r), 10);
  r.start = -30;
  r.end = -10;  // Python slices count from the end
  EXPECT_EQ(index_frames(r, 110).begin, 10 + 70);
  EXPECT_EQ(index_frames(r, 110).end, 10 + 90);
  r.source_path = "./pose_data/humanact12/humanact12/P01.npy";
  EXPECT_EQ(index_frames(r, 33).length(), 33);
  EXPECT_EQ(index_relative_source(r, "index.csv"), "humanact12/humanact12/P01.npy");
  r.source_path = "./pose_data/../../etc/passwd";
  EXPECT_THROW(index_relative_source(r, "index.csv"), Error);
}

TEST(AmassIndex, TheBundledIndexReadsAsReleased) {
  const std::vector<IndexRow> rows = read_humanml3d_index(test::source_dir() + "/configs/humanml3d_amass/index.csv");
  ASSERT_EQ(rows.size(), 14616u);
  EXPECT_EQ(rows[0].id, "000000");
  EXPECT_EQ(rows[0].end, 117);
  EXPECT_EQ(rows[1].end, -1);
  EXPECT_TRUE(is_humanact12_row(rows[1]));
  EXPECT_EQ(rows.back().id, "014615");
  for (const IndexRow& r : rows) EXPECT_NO_THROW(index_relative_source(r, "index.csv")) << r.line;
}

TEST(AmassIndex, BadIndexFilesNameTheLine) {
  test::TempDir dir("idx");
  const std::pair<const char*, const char*> bad[] = {
      {"path,start,end,name\n", "header"},
      {"source_path,start_frame,end_frame,new_name\n./pose_data/a.npy,0,x,000000.npy\n", "end_frame: row 2"},
      {"source_path,start_frame,end_frame,new_name\n./pose_data/a.npy,0,10\n", "row: row 2"},
      {"source_path,start_frame,end_frame,new_name\n./pose_data/a.npy,0,1,a.npy\n./pose_data/b.npy,0,1,a.npy\n",
       "appears twice"},
      {"source_path,start_frame,end_frame,new_name\n./pose_data/a.npy,0,1,000000\n", "new_name"}};
  for (const auto& [text, says] : bad) {
    write(dir / "index.csv", text);
    try {
      read_humanml3d_index(dir / "index.csv");
      ADD_FAILURE() << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("index.csv"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace mg
