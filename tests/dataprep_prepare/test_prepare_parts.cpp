// Building blocks of prepare: caption mirroring, the clip plan (length filter and
// segment captions) and parallel_for's deterministic order and errors.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>

#include "core/parallel_for.h"
#include "dataprep/motion/skeleton.h"
#include "dataprep/prepare/caption_mirror.h"
#include "dataprep/prepare/clip_plan.h"

namespace mg {
namespace {

TEST(CaptionMirror, SwapsSidesAndTurningSense) {
  EXPECT_EQ(mirror_caption_text("A man kicks with his left leg, then turns right."),
            "A man kicks with his right leg, then turns left.");
  EXPECT_EQ(mirror_caption_text("Left hand up; walks clockwise"), "Right hand up; walks counterclockwise");
  EXPECT_EQ(mirror_caption_text("turns counter-clockwise and anticlockwise"), "turns clockwise and clockwise");
  EXPECT_EQ(mirror_caption_text("LEFT leftwards bright lefty"), "RIGHT rightwards bright lefty");
  Caption c{"kicks left", "kick/VERB left/ADJ", 1.0, 2.0};
  Caption m = mirror_caption(c);
  EXPECT_EQ(m.text, "kicks right");
  EXPECT_EQ(m.tokens, "kick/VERB right/ADJ");
  EXPECT_EQ(m.start, 1.0);
  EXPECT_EQ(m.end, 2.0);
}

TEST(ClipPlan, LengthFilterSegmentsAndOffsets) {
  const Skeleton& sk = humanml3d_skeleton();  // min 40 rows, 20 fps
  std::vector<std::string> ids{"a", "short", "long", "segonly", "nocap"};
  std::vector<int64_t> rows{100, 39, 200, 150, 80};
  std::vector<Caption> whole{{"w", "", 0, 0}};
  std::vector<Caption> segs{{"s1", "", 0.0, 2.5}, {"s2", "", 1.0, 2.0}, {"s3", "", 0.5, 30.0}};
  std::vector<Caption> none;
  std::vector<const std::vector<Caption>*> caps{&whole, &whole, &whole, &segs, &none};
  SkipLog clip_skips, caption_skips;
  ClipPlan p = plan_clips(ids, rows, caps, 0, 200, sk, clip_skips, caption_skips);
  ASSERT_EQ(p.clips.size(), 2u);
  EXPECT_EQ(p.clips[0].id, "a");
  EXPECT_EQ(p.clips[1].id, "segonly");
  EXPECT_EQ(p.offsets, (std::vector<int64_t>{0, 100, 250}));
  // s1: rows [0, 50) kept; s2: [20, 40) = 20 rows dropped; s3: [10, 150) clamped = 140 kept.
  ASSERT_EQ(p.clips[1].captions.size(), 2u);
  EXPECT_EQ(p.clips[1].captions[1].text, "s3");
  EXPECT_EQ(p.dropped_captions, 1);
  EXPECT_EQ(clip_skips.count("shorter than data.min_len rows"), 1);
  EXPECT_EQ(clip_skips.count("not shorter than data.max_len rows"), 1);
  EXPECT_EQ(clip_skips.count("no captions"), 1);
  EXPECT_EQ(effective_min_len(0, kit_skeleton()), 24);
}

TEST(ParallelFor, EverySlotOnceAndLowestErrorWins) {
  std::vector<int> hits(1000, 0);
  parallel_for(1000, 2, [&](int64_t i) { hits[size_t(i)] += 1; });
  for (int h : hits) ASSERT_EQ(h, 1);
  for (int threads : {1, 2, 4}) {
    try {
      parallel_for(200, threads, [&](int64_t i) {
        if (i == 150 || i == 37) throw std::runtime_error("at " + std::to_string(i));
      });
      FAIL() << "no error";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "at 37") << threads;
    }
  }
}

}  // namespace
}  // namespace mg
