// Synthetic dataset structure: determinism, families, lengths, skeleton, ground, splits.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "core/error.h"
#include "dataprep/motion/skeleton.h"
#include "dataprep/synthetic/synthetic.h"
#include "tests/dataprep_synthetic/clip_measures.h"

namespace mg {
namespace {

SyntheticOptions options(int per_family, int seed = 7) {
  SyntheticOptions o;
  o.clips_per_family = per_family;
  o.seed = seed;
  return o;
}

TEST(Synthetic, SameSeedSameDataDifferentSeedDifferentData) {
  const SyntheticDataset a = generate_synthetic_dataset(options(6));
  const SyntheticDataset b = generate_synthetic_dataset(options(6));
  const SyntheticDataset c = generate_synthetic_dataset(options(6, 8));
  ASSERT_EQ(a.clips.size(), b.clips.size());
  int differ = 0;
  for (size_t i = 0; i < a.clips.size(); ++i) {
    EXPECT_EQ(a.clips[i].id, b.clips[i].id);
    EXPECT_EQ(a.clips[i].positions, b.clips[i].positions) << a.clips[i].id;
    ASSERT_EQ(a.clips[i].captions.size(), b.clips[i].captions.size());
    for (size_t k = 0; k < a.clips[i].captions.size(); ++k)
      EXPECT_EQ(a.clips[i].captions[k].text, b.clips[i].captions[k].text);
    differ += a.clips[i].positions != c.clips[i].positions;
  }
  EXPECT_EQ(a.splits, b.splits);
  EXPECT_EQ(differ, static_cast<int>(a.clips.size()));
  // The streaming API's clip k is the batch's k-th clip.
  EXPECT_EQ(synthetic_clip(options(6), 13).positions, a.clips[13].positions);
}

TEST(Synthetic, EveryFamilyWithValidLengthsAndCaptions) {
  const int per = 12;
  const std::vector<RawClip> clips = generate_synthetic(options(per));
  const std::vector<std::string>& fam = synthetic_families();
  ASSERT_GE(fam.size(), 8u);
  ASSERT_EQ(clips.size(), fam.size() * per);
  std::set<std::string> ids;
  for (size_t i = 0; i < clips.size(); ++i) {
    const RawClip& c = clips[i];
    ids.insert(c.id);
    EXPECT_EQ(c.id.rfind(fam[i / per] + "_", 0), 0u) << c.id;
    EXPECT_EQ(c.joints, 22);
    EXPECT_GE(c.frames, 40) << c.id;
    EXPECT_LE(c.frames, 196) << c.id;
    EXPECT_EQ(c.positions.size(), static_cast<size_t>(c.frames) * 66);
    ASSERT_GE(c.captions.size(), 2u) << c.id;
    EXPECT_LE(c.captions.size(), 3u) << c.id;
    std::set<std::string> texts;
    for (const Caption& cap : c.captions) {
      texts.insert(cap.text);
      EXPECT_EQ(cap.start, 0.0);
      EXPECT_EQ(cap.end, 0.0);
    }
    EXPECT_EQ(texts.size(), c.captions.size()) << c.id << ": paraphrases must differ";
    for (double v : c.positions) ASSERT_TRUE(std::isfinite(v)) << c.id;
  }
  EXPECT_EQ(ids.size(), clips.size());
}

TEST(Synthetic, BoneLengthsAreTheTargetSkeletons) {
  const Skeleton& sk = humanml3d_skeleton();
  const auto& target = humanml3d_target_offsets();
  double worst = 0;
  for (const RawClip& c : generate_synthetic(options(3)))
    for (int64_t t = 0; t < c.frames; ++t)
      for (int j = 1; j < 22; ++j) {
        const double* a = test::joint_at(c, t, j), *b = test::joint_at(c, t, sk.parents[j]);
        const double len = std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                                     (a[2] - b[2]) * (a[2] - b[2]));
        const double want = std::sqrt(target[j][0] * target[j][0] + target[j][1] * target[j][1] +
                                      target[j][2] * target[j][2]);
        worst = std::max(worst, std::fabs(len - want));
      }
  EXPECT_LT(worst, 1e-12);
}

TEST(Synthetic, FeetStayOnTheGround) {
  for (const RawClip& c : generate_synthetic(options(4))) {
    double lowest_all = 1e9;
    for (int64_t t = 0; t < c.frames; ++t) {
      double lowest = 1e9;
      for (int j : {7, 8, 10, 11}) lowest = std::min(lowest, test::joint_at(c, t, j)[1]);
      for (int j = 0; j < 22; ++j) lowest_all = std::min(lowest_all, test::joint_at(c, t, j)[1]);
      // Only jumps leave the ground; everything else stands on it in every frame.
      if (c.id.rfind("jump", 0) != 0) {
        ASSERT_NEAR(lowest, 0.0, 1e-12) << c.id << " frame " << t;
      }
    }
    EXPECT_NEAR(lowest_all, 0.0, 1e-12) << c.id;
  }
}

TEST(Synthetic, WalksHaveFootContacts) {
  // docs/motion-representation.md#foot-contacts: contact when the squared per-frame displacement < 0.002 m^2.
  SyntheticOptions o = options(10);
  for (int64_t k = 0; k < o.clips_per_family; ++k) {  // family 0 = walk
    const RawClip c = synthetic_clip(o, k);
    ASSERT_EQ(c.id.rfind("walk", 0), 0u);
    for (int j : {7, 8, 10, 11}) {
      int contacts = 0;
      for (int64_t t = 0; t + 1 < c.frames; ++t) {
        const double* a = test::joint_at(c, t, j), *b = test::joint_at(c, t + 1, j);
        const double d2 = (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                          (a[2] - b[2]) * (a[2] - b[2]);
        contacts += d2 < 0.002;
      }
      EXPECT_GT(contacts, (c.frames - 1) / 5) << c.id << " joint " << j;
      EXPECT_LT(contacts, c.frames - 1) << c.id << " joint " << j << ": the foot never lifts";
    }
  }
}

TEST(Synthetic, SplitsAreDisjointCompleteAndPerFamily) {
  SyntheticOptions o = options(20);
  o.val_fraction = 0.1;
  const auto splits = synthetic_splits(o);
  std::set<std::string> all;
  size_t total = 0;
  for (const char* s : {"train", "val", "test"}) {
    ASSERT_TRUE(splits.count(s)) << s;
    total += splits.at(s).size();
    all.insert(splits.at(s).begin(), splits.at(s).end());
  }
  const size_t n = synthetic_families().size() * 20;
  EXPECT_EQ(total, n);
  EXPECT_EQ(all.size(), n);
  EXPECT_EQ(splits.at("val").size(), synthetic_families().size() * 2);  // round(20 * 0.1)
  EXPECT_EQ(splits.at("test").size(), synthetic_families().size() * 2);
  for (const std::string& f : synthetic_families()) {
    int in_val = 0;
    for (const std::string& id : splits.at("val")) in_val += id.rfind(f + "_", 0) == 0;
    EXPECT_EQ(in_val, 2) << f;
  }
  EXPECT_EQ(synthetic_splits(o), splits);
  o.seed = 99;
  EXPECT_NE(synthetic_splits(o).at("val"), splits.at("val"));
}

// Train clips get copies with their captions and split; val and test clips none. Copy 0
// is the clip of a dataset without copies; copy 1 differs from it in the lead-in alone,
// copy 2 from copy 1 in the tail alone.
TEST(Synthetic, FramingCopiesOfTrainClipsDifferInOneEnd) {
  SyntheticOptions one = options(10);
  one.framing = 1.0;
  SyntheticOptions three = one;
  three.framings = 3;
  const auto plain_splits = synthetic_splits(one);
  const size_t n_train = plain_splits.at("train").size();
  ASSERT_GT(n_train, 0u);
  ASSERT_EQ(synthetic_clip_count(three), synthetic_clip_count(one) + 2 * int64_t(n_train));
  const auto splits = synthetic_splits(three);
  EXPECT_EQ(splits.at("val"), plain_splits.at("val"));
  EXPECT_EQ(splits.at("test"), plain_splits.at("test"));
  EXPECT_EQ(splits.at("train").size(), 3 * n_train);
  std::map<std::string, RawClip> by_id;
  for (RawClip& c : generate_synthetic(three)) by_id.emplace(c.id, std::move(c));
  ASSERT_EQ(by_id.size(), size_t(synthetic_clip_count(three)));
  for (const auto& [name, ids] : splits)
    for (const std::string& id : ids) EXPECT_EQ(by_id.count(id), 1u) << name << " " << id;
  auto first = [](const RawClip& c) {
    return std::vector<double>(c.positions.begin(), c.positions.begin() + c.joints * 3);
  };
  auto last = [](const RawClip& c) {
    return std::vector<double>(c.positions.end() - c.joints * 3, c.positions.end());
  };
  std::set<std::string> train(plain_splits.at("train").begin(), plain_splits.at("train").end());
  for (const RawClip& plain : generate_synthetic(one)) {
    const RawClip& c0 = by_id.at(plain.id);
    EXPECT_EQ(c0.positions, plain.positions) << plain.id;
    if (!train.count(plain.id)) {
      EXPECT_EQ(by_id.count(plain.id + "_f1"), 0u) << plain.id;
      continue;
    }
    const RawClip& c1 = by_id.at(plain.id + "_f1");
    const RawClip& c2 = by_id.at(plain.id + "_f2");
    for (const RawClip* c : {&c1, &c2}) {
      ASSERT_EQ(c->captions.size(), plain.captions.size());
      for (size_t i = 0; i < c->captions.size(); ++i) EXPECT_EQ(c->captions[i].text, plain.captions[i].text);
    }
    EXPECT_NE(first(c1), first(c0)) << plain.id;
    EXPECT_EQ(last(c1), last(c0)) << plain.id;
    EXPECT_EQ(first(c2), first(c1)) << plain.id;
    EXPECT_NE(last(c2), last(c1)) << plain.id;
  }
}

TEST(Synthetic, BadOptionsNameTheKey) {
  SyntheticOptions o;
  o.clips_per_family = 0;
  try {
    generate_synthetic(o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2);
    EXPECT_NE(std::string(e.what()).find("data.synthetic.clips_per_family"), std::string::npos);
  }
  o.clips_per_family = 2;
  o.val_fraction = 0.5;
  EXPECT_THROW(synthetic_splits(o), Error);
  o.val_fraction = 0.1;
  EXPECT_THROW(synthetic_clip(o, synthetic_clip_count(o)), Error);
  o.framings = 0;
  try {
    synthetic_clip_count(o);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("data.synthetic.framings"), std::string::npos);
  }
}

}  // namespace
}  // namespace mg
