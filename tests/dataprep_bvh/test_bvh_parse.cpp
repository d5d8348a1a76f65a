// BVH parser and FK: the CMU fixtures, hand-derived FK, and every malformed-input error.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "dataprep/bvh/bvh_file.h"
#include "tests/common/test_env.h"
#include "tests/dataprep_bvh/bvh_test_util.h"

namespace mg {
namespace {

struct FixtureFacts {
  const char* file;
  int64_t frames;
};

TEST(BvhParse, CmuFixturesHaveTheDocumentedShape) {
  MG_REQUIRE_FIXTURES();
  for (const FixtureFacts& f : {FixtureFacts{"bvh/cmu_131_01.bvh", 994},
                                FixtureFacts{"bvh/cmu_131_02.bvh", 1247},
                                FixtureFacts{"bvh/cmu_131_03.bvh", 1102}}) {
    const BvhMotion m = read_bvh(test::fixture(f.file));
    EXPECT_EQ(m.joints.size(), 31u) << f.file;
    EXPECT_EQ(m.end_sites.size(), 7u) << f.file;
    EXPECT_EQ(m.channels, 96) << f.file;
    EXPECT_EQ(m.frames, f.frames) << f.file;
    EXPECT_DOUBLE_EQ(m.frame_time, 0.0083333) << f.file;
    EXPECT_EQ(m.values.size(), static_cast<size_t>(f.frames) * 96) << f.file;
    EXPECT_EQ(m.joints[0].name, "Hips");
    EXPECT_EQ(m.joints[0].channels.size(), 6u);
    // Mixed orders: legs Z-Y-X, arms Z-X-Y (the fixtures' PROVENANCE.md).
    const BvhJoint& hip = m.joints[m.find("LeftHip")];
    const BvhJoint& elbow = m.joints[m.find("LeftElbow")];
    EXPECT_EQ(hip.channels[1], BvhChannel::Yrotation);
    EXPECT_EQ(elbow.channels[1], BvhChannel::Xrotation);
    EXPECT_EQ(m.joints[m.find("LeftKnee")].parent, m.find("LeftHip"));
  }
}

TEST(BvhParse, FirstFrameValuesAsWritten) {
  MG_REQUIRE_FIXTURES();
  const BvhMotion m = read_bvh(test::fixture("bvh/cmu_131_01.bvh"));
  // "5.2300 16.9002 -33.8986 -5.4029 9.8098 10.4956 0.0000 ..." (first frame line).
  EXPECT_DOUBLE_EQ(m.values[0], 5.23);
  EXPECT_DOUBLE_EQ(m.values[1], 16.9002);
  EXPECT_DOUBLE_EQ(m.values[5], 10.4956);
  const BvhJoint& lhip = m.joints[m.find("LeftHip")];
  EXPECT_DOUBLE_EQ(lhip.offset[0], 1.24777);
  EXPECT_DOUBLE_EQ(lhip.offset[1], -1.64261);
}

TEST(BvhFk, HandDerivedChannelOrder) {
  // Frame 1: root at (1,2,3), Z 90 then X 90 (file order Z, Y, X: R = Rz Ry Rx).
  // Child offset (0,1,0): Rx(90) -> (0,0,1); Rz(90) leaves it -> child = (1,2,4).
  const BvhMotion m = parse_bvh(test::tiny_bvh(), "tiny.bvh");
  const std::vector<double> g = bvh_global_positions(m);
  ASSERT_EQ(g.size(), 2u * 2 * 3);
  EXPECT_NEAR(g[3 + 0], 0, 1e-12);  // frame 0 child at (0,1,0)
  EXPECT_NEAR(g[3 + 1], 1, 1e-12);
  const double* root = &g[6];
  const double* child = &g[9];
  EXPECT_NEAR(root[0], 1, 1e-12);
  EXPECT_NEAR(root[1], 2, 1e-12);
  EXPECT_NEAR(root[2], 3, 1e-12);
  EXPECT_NEAR(child[0], 1, 1e-12);
  EXPECT_NEAR(child[1], 2, 1e-12);
  EXPECT_NEAR(child[2], 4, 1e-12);
}

TEST(BvhFk, CmuFixtureMatchesPythonOracle) {
  MG_REQUIRE_FIXTURES();
  MG_REQUIRE_PYTHON("numpy,scipy");
  const std::string path = test::fixture("bvh/cmu_131_03.bvh");
  const BvhMotion m = read_bvh(path);
  const std::vector<double> g = bvh_global_positions(m);
  const std::vector<int> frames = {0, 517, 1101};
  std::string log;
  const std::vector<double> want = test::python_bvh_fk(path, frames, &log);
  ASSERT_EQ(want.size(), frames.size() * 31 * 3) << log;
  double worst = 0;
  for (size_t k = 0; k < frames.size(); ++k)
    for (int i = 0; i < 31 * 3; ++i)
      worst = std::max(worst, std::fabs(g[frames[k] * 93 + i] - want[k * 93 + i]));
  EXPECT_LT(worst, 1e-8);
}

// One malformed variant of tiny_bvh(): replace `from` by `to`; expect both substrings.
struct Malformed {
  const char* what;
  const char* from;
  const char* to;
  const char* message;
  const char* line;
};

TEST(BvhParse, MalformedInputsNameFileAndLine) {
  const Malformed cases[] = {
      {"missing HIERARCHY", "HIERARCHY\n", "", "no HIERARCHY", "line 1"},
      {"missing MOTION", "MOTION\n", "", "no MOTION", "bad.bvh"},
      {"bad channel count", "CHANNELS 3 Zrotation Xrotation Yrotation",
       "CHANNELS 4 Zrotation Xrotation Yrotation Xrotation", "bad channel count 4", "line 9"},
      {"fewer channel names", "CHANNELS 3 Zrotation Xrotation Yrotation",
       "CHANNELS 3 Zrotation Xrotation", "fewer names", "line 9"},
      {"unknown channel", "Xrotation Yrotation\n", "Wrotation Yrotation\n",
       "unknown channel name 'Wrotation'", "line 9"},
      {"short OFFSET", "OFFSET 0 1 0\n    CHANNELS", "OFFSET 0 1\n    CHANNELS",
       "OFFSET needs 3 numbers", "line 8"},
      {"wrong value count", "1 2 3 90 0 90 0 0 0\n", "1 2 3 90 0 90 0 0\n",
       "has 8 values, expected 9", "line 20"},
      {"non-numeric value", "1 2 3 90", "1 2 x3 90", "non-numeric value 'x3'", "line 20"},
      {"Frames mismatch", "Frames: 2", "Frames: 3", "Frames: 3 but the file has 2", "line 17"},
      {"huge Frames", "Frames: 2", "Frames: 99999999999999", "but the file has 2", "line 17"},
      {"fractional Frames", "Frames: 2", "Frames: 2.5", "non-negative integer", "line 17"},
      {"bad Frame Time", "Frame Time: 0.05", "Frame Time: fast", "needs one number", "line 18"},
      {"missing closing brace", "    }\n  }\n}\n", "    }\n  }\n", "unbalanced braces",
       "line 14"},
      {"extra closing brace", "  }\n}\n", "  }\n}\n}\n", "unexpected '}'", "line 16"},
      {"JOINT without brace", "JOINT Child\n  {\n", "JOINT Child\n", "expected '{'", "line 7"},
  };
  for (const Malformed& c : cases) {
    std::string text = test::tiny_bvh();
    const size_t p = text.find(c.from);
    ASSERT_NE(p, std::string::npos) << c.what;
    text.replace(p, std::string(c.from).size(), c.to);
    try {
      parse_bvh(text, "bad.bvh");
      ADD_FAILURE() << c.what << ": no error";
    } catch (const Error& e) {
      const std::string msg = e.what();
      EXPECT_EQ(e.exit_code(), 2) << c.what;
      EXPECT_NE(msg.find("bad.bvh"), std::string::npos) << c.what << ": " << msg;
      EXPECT_NE(msg.find(c.message), std::string::npos) << c.what << ": " << msg;
      EXPECT_NE(msg.find(c.line), std::string::npos) << c.what << ": " << msg;
    }
  }
}

TEST(BvhParse, LayoutFreeHierarchyAndCrlf) {
  // Same file with CRLF endings or without indentation parses the same.
  std::string text = test::tiny_bvh();
  std::string crlf;
  for (char c : text) crlf += c == '\n' ? std::string("\r\n") : std::string(1, c);
  std::string flat;
  for (size_t i = 0; i < text.size(); ++i)
    if (text[i] != ' ' || (i > 0 && text[i - 1] != '\n' && text[i - 1] != ' ')) flat += text[i];
  const BvhMotion a = parse_bvh(text, "a"), b = parse_bvh(crlf, "b"), c = parse_bvh(flat, "c");
  EXPECT_EQ(a.values, b.values);
  EXPECT_EQ(a.values, c.values);
  EXPECT_EQ(c.joints.size(), 2u);
  EXPECT_EQ(c.joints[1].offset[1], 1.0);
}

TEST(BvhParse, UnreadableFileIsBadInput) {
  try {
    read_bvh("/nonexistent/x.bvh");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.bvh"), std::string::npos);
  }
}

}  // namespace
}  // namespace mg
