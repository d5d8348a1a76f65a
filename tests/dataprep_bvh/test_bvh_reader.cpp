// BVH -> RawClip: joint map, metres, 20 fps, side captions, unknown skeletons.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/atomic_file.h"
#include "core/error.h"
#include "dataprep/bvh/bvh_reader.h"
#include "dataprep/layout/caption_side_file.h"
#include "dataprep/motion/features.h"
#include "tests/common/test_env.h"
#include "tests/dataprep_bvh/bvh_test_util.h"

namespace mg {
namespace {

using test::kParents;

double joint(const RawClip& c, int64_t t, int j, int axis) {
  return c.positions[(t * 22 + j) * 3 + axis];
}
double bone_length(const RawClip& c, int64_t t, int j) {
  double s = 0;
  for (int k = 0; k < 3; ++k) {
    const double d = joint(c, t, j, k) - joint(c, t, kParents[j], k);
    s += d * d;
  }
  return std::sqrt(s);
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TEST(BvhReader, CmuClipsMapToPlausibleHumanInMetres) {
  MG_REQUIRE_FIXTURES();
  // Source frames F at 120 fps -> floor((F - 1) / 6) + 1 frames at 20 fps.
  const std::pair<const char*, int64_t> clips[] = {
      {"bvh/cmu_131_01.bvh", 166}, {"bvh/cmu_131_02.bvh", 208}, {"bvh/cmu_131_03.bvh", 184}};
  for (const auto& [file, frames] : clips) {
    const RawClip c = read_bvh_clip(test::fixture(file));
    ASSERT_EQ(c.frames, frames) << file;
    EXPECT_EQ(c.joints, 22);
    EXPECT_EQ(c.id, std::filesystem::path(file).stem().string());
    ASSERT_EQ(c.positions.size(), static_cast<size_t>(frames) * 66);
    for (int j : {4, 5}) EXPECT_GT(bone_length(c, 0, j), 0.3) << "femur " << file;
    for (int j : {4, 5}) EXPECT_LT(bone_length(c, 0, j), 0.5) << "femur " << file;
    for (int j : {7, 8}) EXPECT_NEAR(bone_length(c, 0, j), 0.39, 0.08) << "shin " << file;
    for (int j : {18, 19}) EXPECT_NEAR(bone_length(c, 0, j), 0.27, 0.07) << "upper arm";
    for (int j = 1; j < 22; ++j) EXPECT_GT(bone_length(c, 0, j), 0.02) << "no zero bones";
    // Standing height: pelvis about 0.95 m above the lowest point, head above the neck.
    double floor = 1e9;
    for (int64_t t = 0; t < c.frames; ++t)
      for (int j = 0; j < 22; ++j) floor = std::min(floor, joint(c, t, j, 1));
    EXPECT_NEAR(joint(c, 0, 0, 1) - floor, 0.95, 0.1) << file;
    EXPECT_GT(joint(c, 0, 15, 1), joint(c, 0, 12, 1));
  }
}

TEST(BvhReader, FeetTouchTheFloorAndTheWalkTravels) {
  MG_REQUIRE_FIXTURES();
  const RawClip c = read_bvh_clip(test::fixture("bvh/cmu_131_01.bvh"));
  double floor = 1e9;
  for (int64_t t = 0; t < c.frames; ++t)
    for (int j = 0; j < 22; ++j) floor = std::min(floor, joint(c, t, j, 1));
  int grounded = 0;  // frames whose lowest foot joint is within 8 cm of the floor
  for (int64_t t = 0; t < c.frames; ++t) {
    double lowest = 1e9;
    for (int j : {7, 8, 10, 11}) lowest = std::min(lowest, joint(c, t, j, 1) - floor);
    grounded += lowest < 0.08;
  }
  EXPECT_EQ(grounded, c.frames);
  const int64_t T = c.frames - 1;
  const double dx = joint(c, T, 0, 0) - joint(c, 0, 0, 0), dz = joint(c, T, 0, 2) - joint(c, 0, 0, 2);
  EXPECT_GT(std::hypot(dx, dz), 2.0);  // "start, walk, stop": about 2.6 m
}

TEST(BvhReader, CmuClipsGoThroughFeatureExtraction) {
  MG_REQUIRE_FIXTURES();
  // The joint map leaves no zero or antiparallel bone that would make the features NaN
  // (docs/motion-representation.md#failure-cases); the walk moves forward in the facing frame (dim 2).
  for (const char* file : {"bvh/cmu_131_01.bvh", "bvh/cmu_131_02.bvh", "bvh/cmu_131_03.bvh"}) {
    const RawClip c = read_bvh_clip(test::fixture(file));
    const ExtractedMotion m = extract_features(c.positions, c.frames, humanml3d_skeleton(),
                                               humanml3d_target_offsets(), c.id);
    ASSERT_EQ(m.rows, c.frames - 1);
    double forward = 0;
    for (int64_t r = 0; r < m.rows; ++r) {
      for (int d = 0; d < m.dim; ++d) ASSERT_TRUE(std::isfinite(m.features[r * m.dim + d])) << file;
      forward += m.features[r * m.dim + 2];
    }
    EXPECT_GT(forward, 1.0) << file << ": metres travelled forward (dim 2 summed)";
  }
}

TEST(BvhReader, ResamplingPicksEverySixthFkFrame) {
  MG_REQUIRE_FIXTURES();
  const std::string path = test::fixture("bvh/cmu_131_02.bvh");
  const BvhMotion m = read_bvh(path);
  const std::vector<double> g = bvh_global_positions(m);
  const RawClip c = read_bvh_clip(path);
  const int head = m.find("Head"), knee = m.find("RightKnee");
  for (int64_t k : {0, 1, 100, 207}) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(joint(c, k, 15, a), g[(6 * k * 31 + head) * 3 + a] * kCmuBvhScale, 1e-12);
      EXPECT_NEAR(joint(c, k, 5, a), g[(6 * k * 31 + knee) * 3 + a] * kCmuBvhScale, 1e-12);
    }
  }
}

TEST(BvhReader, MotionBuilderNamingMapsLikeTheMaxNaming) {
  MG_REQUIRE_FIXTURES();
  // The same skeleton under cgspeed's MotionBuilder joint names (cmu_mb profile) must map
  // to the same 22 positions as under the 3dsMax names of the fixture (cmu_max).
  const std::map<std::string, std::string> rename = {
      {"LeftHip", "LeftUpLeg"},     {"LeftKnee", "LeftLeg"},       {"LeftAnkle", "LeftFoot"},
      {"LeftToe", "LeftToeBase"},   {"RightHip", "RightUpLeg"},    {"RightKnee", "RightLeg"},
      {"RightAnkle", "RightFoot"},  {"RightToe", "RightToeBase"},  {"Chest", "Spine"},
      {"Chest2", "Spine1"},         {"lowerneck", "Neck"},         {"Neck", "Neck1"},
      {"LeftCollar", "LeftShoulder"}, {"LeftShoulder", "LeftArm"}, {"LeftElbow", "LeftForeArm"},
      {"LeftWrist", "LeftHand"},    {"RightCollar", "RightShoulder"},
      {"RightShoulder", "RightArm"}, {"RightElbow", "RightForeArm"}, {"RightWrist", "RightHand"}};
  const std::string path = test::fixture("bvh/cmu_131_02.bvh");
  const std::string text = read_file(path);
  std::string renamed;
  size_t start = 0;
  while (start < text.size()) {  // rename the word after each JOINT keyword, line by line
    size_t end = text.find('\n', start);
    end = end == std::string::npos ? text.size() : end + 1;
    std::string line = text.substr(start, end - start);
    const size_t k = line.find("JOINT ");
    if (k != std::string::npos) {
      const size_t b = k + 6, e = line.find_first_of("\r\n", b);
      const auto it = rename.find(line.substr(b, e - b));
      if (it != rename.end()) line = line.substr(0, b) + it->second + line.substr(e);
    }
    renamed += line;
    start = end;
  }
  const BvhMotion max = read_bvh(path), mb = parse_bvh(renamed, "mb.bvh");
  EXPECT_EQ(map_bvh_skeleton(max).profile, "cmu_max");
  EXPECT_EQ(map_bvh_skeleton(mb).profile, "cmu_mb");
  int64_t t1 = 0, t2 = 0;
  EXPECT_EQ(bvh_to_smpl22(max, 0, &t1), bvh_to_smpl22(mb, 0, &t2));
  EXPECT_EQ(t1, t2);
}

TEST(BvhReader, UnknownSkeletonListsMissingJoints) {
  test::TempDir dir("bvh");
  write_text(dir / "odd.bvh", test::tiny_bvh());
  try {
    read_bvh_clip(dir / "odd.bvh");
    FAIL() << "no error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_EQ(e.exit_code(), 2);
    EXPECT_NE(msg.find("odd.bvh"), std::string::npos) << msg;
    EXPECT_NE(msg.find("unknown skeleton"), std::string::npos) << msg;
    EXPECT_NE(msg.find("lacks joints"), std::string::npos) << msg;
    EXPECT_NE(msg.find("LeftHip"), std::string::npos) << msg;  // closest: cmu_max (has Hips)
    EXPECT_NE(msg.find("RightWrist"), std::string::npos) << msg;
  }
}

TEST(BvhReader, CaptionSideFile) {
  test::TempDir dir("cap");
  write_text(dir / "c.txt",
             "// captions\n131_01#a person walks forward and stops.\n\n"
             "131_01#someone takes a few steps#a/DET#0.5#2.0\n131_03 # a person hops\r\n");
  const auto caps = read_caption_side_file(dir / "c.txt");
  ASSERT_EQ(caps.size(), 2u);
  ASSERT_EQ(caps.at("131_01").size(), 2u);
  EXPECT_EQ(caps.at("131_01")[0].text, "a person walks forward and stops.");
  EXPECT_EQ(caps.at("131_01")[1].tokens, "a/DET");
  EXPECT_DOUBLE_EQ(caps.at("131_01")[1].start, 0.5);
  EXPECT_DOUBLE_EQ(caps.at("131_01")[1].end, 2.0);
  EXPECT_EQ(caps.at("131_03")[0].text, "a person hops");
  const std::pair<const char*, const char*> bad[] = {
      {"131_01#ok\n131_01 no hash\n", "line 2"}, {"#caption\n", "empty clip id"},
      {"a#\n", "empty caption"}, {"a#b#t#zero#1\n", "not a number of seconds"}, {"a#b#c\n", "2 or 5"}};
  for (const auto& [text, want] : bad) {
    write_text(dir / "bad.txt", text);
    try {
      read_caption_side_file(dir / "bad.txt");
      ADD_FAILURE() << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.txt"), std::string::npos) << e.what();
    }
  }
}

TEST(BvhReader, FolderWithCaptions) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir("dir");
  namespace fs = std::filesystem;
  for (const char* f : {"cmu_131_01.bvh", "cmu_131_03.bvh"})
    fs::create_symlink(test::fixture(std::string("bvh/") + f), dir / f);
  write_text(dir / "captions.txt", "cmu_131_03#a person hops forward\n");
  BvhOptions opts;
  opts.dir = dir.path();
  opts.captions = dir / "captions.txt";
  const std::vector<RawClip> clips = read_bvh_dir(opts);
  ASSERT_EQ(clips.size(), 2u);
  EXPECT_EQ(clips[0].id, "cmu_131_01");
  EXPECT_TRUE(clips[0].captions.empty());
  ASSERT_EQ(clips[1].captions.size(), 1u);
  EXPECT_EQ(clips[1].captions[0].text, "a person hops forward");
  EXPECT_EQ(bvh_input_files(opts).back(), opts.captions);

  write_text(dir / "captions.txt", "cmu_131_09#typo\n");
  EXPECT_THROW(read_bvh_dir(opts), Error);
  opts.dir = dir / "empty";
  fs::create_directory(opts.dir);
  EXPECT_THROW(read_bvh_dir(opts), Error);
}

}  // namespace
}  // namespace mg
