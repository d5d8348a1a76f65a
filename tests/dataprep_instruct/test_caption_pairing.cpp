// Caption spans -> code ranges, computed by hand from the rule
// codes[floor((t0*fps - start)/4) : floor((t1*fps - start)/4)], clamped to [0, L].
#include "core/error.h"
#include "dataprep/instruct/caption_pairing.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

MotionCaptions captions() {
  MotionCaptions m;
  m.fps = 20;
  m.clips = 2;
  m.text = {"whole", "span", "tiny span", "span of a crop", "", "past the end"};
  m.motion = {0, 0, 0, 1, 1, 1};
  m.start = {0, 1.0, 0.0, 0.5, 0, 2.0};
  m.end = {0, 2.2, 0.3, 3.0, 0, 100.0};
  return m;
}

CodesFile codes() {
  CodesFile c;
  c.ids = {"a", "b", "b#crop1"};
  c.motion = {0, 1, 1};
  c.start = {0, 2, 3};
  c.offsets = {0, 12, 28, 44};
  c.codes.assign(44, 1);
  return c;
}

bool same(const CaptionSlice& s, int32_t caption, int32_t begin, int32_t end) {
  return s.caption == caption && s.begin == begin && s.end == end;
}

TEST(CaptionPairing, SpansHonoured) {
  InstructOptions o;
  o.min_span_codes = 3;
  CaptionPairing p = pair_captions(captions(), codes(), o, "codes.h5");
  ASSERT_EQ(p.per_sequence.size(), 3u);
  // Clip 0, start 0, L 12: whole; 20..44 frames -> [5, 11); 0..6 frames -> [0, 1) too short.
  ASSERT_EQ(p.per_sequence[0].size(), 2u);
  EXPECT_TRUE(same(p.per_sequence[0][0], 0, 0, 12));
  EXPECT_TRUE(same(p.per_sequence[0][1], 1, 5, 11));
  // Clip 1, start 2, L 16: frames 10..60 -> (8/4, 58/4) = [2, 14); 40.. -> [9, 16).
  ASSERT_EQ(p.per_sequence[1].size(), 2u);
  EXPECT_TRUE(same(p.per_sequence[1][0], 3, 2, 14));
  EXPECT_TRUE(same(p.per_sequence[1][1], 5, 9, 16));
  // Same clip, start 3: (7/4, 57/4) = [1, 14); (37/4) = [9, 16).
  ASSERT_EQ(p.per_sequence[2].size(), 2u);
  EXPECT_TRUE(same(p.per_sequence[2][0], 3, 1, 14));
  EXPECT_TRUE(same(p.per_sequence[2][1], 5, 9, 16));
  EXPECT_EQ(p.short_span, 1);
  EXPECT_EQ(p.empty_text, 2);  // the empty caption, once per sequence of clip 1
}

TEST(CaptionPairing, MinSpanCodesDropsShortSpans) {
  InstructOptions o;  // default 10: the 6-code span of clip 0 goes, whole captions stay
  CaptionPairing p = pair_captions(captions(), codes(), o, "codes.h5");
  ASSERT_EQ(p.per_sequence[0].size(), 1u);
  EXPECT_TRUE(same(p.per_sequence[0][0], 0, 0, 12));
  ASSERT_EQ(p.per_sequence[1].size(), 1u);  // [2,14) = 12 codes stays, [9,16) = 7 goes
  EXPECT_TRUE(same(p.per_sequence[1][0], 3, 2, 14));
  EXPECT_EQ(p.short_span, 2 + 2);
}

TEST(CaptionPairing, SpansIgnoredLikeTheReference) {
  InstructOptions o;
  o.spans = "ignore";
  CaptionPairing p = pair_captions(captions(), codes(), o, "codes.h5");
  ASSERT_EQ(p.per_sequence[0].size(), 3u);
  for (const CaptionSlice& s : p.per_sequence[0]) EXPECT_TRUE(same(s, s.caption, 0, 12));
  ASSERT_EQ(p.per_sequence[1].size(), 2u);
  for (const CaptionSlice& s : p.per_sequence[1]) EXPECT_TRUE(same(s, s.caption, 0, 16));
  EXPECT_EQ(p.short_span, 0);
}

TEST(CaptionPairing, SequenceOfAnUnknownClipIsBadInput) {
  CodesFile c = codes();
  c.motion[2] = 5;
  try {
    pair_captions(captions(), c, InstructOptions{}, "codes.h5");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    EXPECT_EQ(e.field_name(), "/motion");
    EXPECT_EQ(e.file_path(), "codes.h5");
  }
}

}  // namespace
}  // namespace mg
