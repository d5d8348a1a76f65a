// Text determines motion: every parameter a caption names is visible in the motion, and
// the families are told apart by simple measurements (clip_measures.h).
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "dataprep/synthetic/synthetic.h"
#include "tests/dataprep_synthetic/clip_measures.h"

namespace mg {
namespace {

using test::joint_at;

// All clips of one family (24 each: enough to see every parameter value), without the
// uncaptioned framing: these tests measure what the captions describe.
std::vector<RawClip> family(const std::string& name) {
  SyntheticOptions o;
  o.clips_per_family = 24;
  o.framing = 0;
  const auto& fams = synthetic_families();
  const int f = static_cast<int>(std::find(fams.begin(), fams.end(), name) - fams.begin());
  EXPECT_LT(f, static_cast<int>(fams.size())) << name;
  std::vector<RawClip> out;
  for (int i = 0; i < o.clips_per_family; ++i) out.push_back(synthetic_clip(o, f * 24 + i));
  return out;
}

double lowest_foot(const RawClip& c, int64_t t) {
  double y = 1e9;
  for (int j : {7, 8, 10, 11}) y = std::min(y, joint_at(c, t, j)[1]);
  return y;
}

TEST(SyntheticText, WalkPaceAndDirection) {
  std::map<std::string, std::vector<double>> speeds;
  for (const RawClip& c : family("walk")) {
    double left, fwd;
    test::body_displacement(c, &left, &fwd);
    const bool backward = test::captions_say(c, "backward");
    EXPECT_GT(backward ? -fwd : fwd, 1.0) << c.id << ": " << c.captions[0].text;
    EXPECT_LT(std::fabs(left), 0.3) << c.id;
    const char* pace = test::captions_say(c, "slow") ? "slow" : test::captions_say(c, "quick") ||
                       test::captions_say(c, "fast") ? "fast" : "normal";
    if (!backward) speeds[pace].push_back(test::mean_speed(c));
  }
  ASSERT_EQ(speeds.size(), 3u);
  const double slow_max = *std::max_element(speeds["slow"].begin(), speeds["slow"].end());
  const double normal_min = *std::min_element(speeds["normal"].begin(), speeds["normal"].end());
  const double normal_max = *std::max_element(speeds["normal"].begin(), speeds["normal"].end());
  const double fast_min = *std::min_element(speeds["fast"].begin(), speeds["fast"].end());
  EXPECT_LT(slow_max, normal_min);
  EXPECT_LT(normal_max, fast_min);
}

TEST(SyntheticText, RunIsFasterThanWalkAndCurvesAsSaid) {
  double walk_max = 0, run_min = 1e9;
  for (const RawClip& c : family("walk")) walk_max = std::max(walk_max, test::mean_speed(c));
  for (const RawClip& c : family("run")) {
    run_min = std::min(run_min, test::mean_speed(c));
    const double turned = test::total_turn(c);
    const int side = test::caption_side(c);
    if (side == 0) {
      EXPECT_LT(std::fabs(turned), 0.2) << c.id;
    } else {
      EXPECT_GT(side * turned, 0.8) << c.id << ": " << c.captions[0].text;
    }
  }
  EXPECT_GT(run_min, walk_max);
}

TEST(SyntheticText, JumpsLeaveTheGroundAsOftenAsSaid) {
  for (const RawClip& c : family("jump")) {
    double peak = 0;
    for (int64_t t = 0; t < c.frames; ++t) peak = std::max(peak, lowest_foot(c, t));
    EXPECT_GT(peak, 0.1) << c.id;
    const int flights = test::count_runs(c, [&](int64_t t) { return lowest_foot(c, t) > 0.02; });
    EXPECT_EQ(flights, test::caption_count(c)) << c.id << ": " << c.captions[0].text;
    double left, fwd;
    test::body_displacement(c, &left, &fwd);
    if (test::captions_say(c, "forward") || test::captions_say(c, "ahead")) {
      EXPECT_GT(fwd, 0.4 * flights) << c.id;
    } else {
      EXPECT_LT(std::hypot(left, fwd), 0.05) << c.id;
    }
  }
}

TEST(SyntheticText, TurnsGoTheSaidWayBySaidAngle) {
  for (const RawClip& c : family("turn")) {
    const double turned = test::total_turn(c), side = test::caption_side(c);
    ASSERT_NE(side, 0) << c.id;
    double want = M_PI;
    if (test::captions_say(c, "quarter") || test::captions_say(c, "ninety")) want = M_PI / 2;
    if (test::captions_say(c, "full") || test::captions_say(c, "all the way")) want = 2 * M_PI;
    EXPECT_NEAR(turned, side * want, 0.25) << c.id << ": " << c.captions[0].text;
  }
}

TEST(SyntheticText, SidestepsMoveToTheSaidSide) {
  for (const RawClip& c : family("sidestep")) {
    double left, fwd;
    test::body_displacement(c, &left, &fwd);
    const int side = test::caption_side(c), n = test::caption_count(c);
    ASSERT_NE(side, 0) << c.id;
    ASSERT_GE(n, 2) << c.id;
    EXPECT_GT(side * left, 0.28 * n) << c.id << ": " << c.captions[0].text;
    EXPECT_LT(std::fabs(fwd), 0.05) << c.id;
  }
}

TEST(SyntheticText, WavesMoveTheSaidHand) {
  for (const RawClip& c : family("wave")) {
    const int side = test::caption_side(c);
    const double l = test::travel(c, 20), r = test::travel(c, 21);
    EXPECT_GT(side > 0 ? l : r, 5 * (side > 0 ? r : l)) << c.id << ": " << c.captions[0].text;
    // The waving hand goes above the head.
    double top = -1;
    for (int64_t t = 0; t < c.frames; ++t)
      top = std::max(top, joint_at(c, t, side > 0 ? 20 : 21)[1] - joint_at(c, t, 15)[1]);
    EXPECT_GT(top, 0.0) << c.id;
  }
}

TEST(SyntheticText, SquatsDipAsOftenAndAsDeepAsSaid) {
  for (const RawClip& c : family("squat")) {
    const double stand = joint_at(c, 0, 0)[1];
    double low = stand;
    for (int64_t t = 0; t < c.frames; ++t) low = std::min(low, joint_at(c, t, 0)[1]);
    const bool deep = test::captions_say(c, "deep") || test::captions_say(c, "down low") ||
                      test::captions_say(c, "all the way");  // ("shallow" contains "low")
    EXPECT_GT(stand - low, deep ? 0.3 : 0.05) << c.id;
    if (!deep) {
      EXPECT_LT(stand - low, 0.2) << c.id;
    }
    const int dips = test::count_runs(c, [&](int64_t t) { return joint_at(c, t, 0)[1] < stand - 0.04; });
    EXPECT_EQ(dips, test::caption_count(c)) << c.id << ": " << c.captions[0].text;
  }
}

TEST(SyntheticText, KicksRaiseTheSaidFoot) {
  for (const RawClip& c : family("kick")) {
    const int side = test::caption_side(c);
    const int foot = side > 0 ? 10 : 11, other = side > 0 ? 11 : 10;
    const int kicks = test::count_runs(c, [&](int64_t t) { return joint_at(c, t, foot)[1] > 0.4; });
    EXPECT_EQ(kicks, test::caption_count(c)) << c.id << ": " << c.captions[0].text;
    double other_top = 0;
    for (int64_t t = 0; t < c.frames; ++t) other_top = std::max(other_top, joint_at(c, t, other)[1]);
    EXPECT_LT(other_top, 0.05) << c.id;
  }
}

TEST(SyntheticText, PunchesUseTheSaidHand) {
  for (const RawClip& c : family("punch")) {
    const int side = test::caption_side(c);
    // A punch: the wrist is more than 0.45 m in front of the pelvis.
    auto reach = [&](int64_t t, int wrist) {
      const double h = test::facing(c, t);
      const double* w = joint_at(c, t, wrist), *p = joint_at(c, t, 0);
      return (w[0] - p[0]) * std::sin(h) + (w[2] - p[2]) * std::cos(h);
    };
    const int l = test::count_runs(c, [&](int64_t t) { return reach(t, 20) > 0.45; });
    const int r = test::count_runs(c, [&](int64_t t) { return reach(t, 21) > 0.45; });
    if (side > 0) {
      EXPECT_EQ(r, 0) << c.id;
    } else if (side < 0) {
      EXPECT_EQ(l, 0) << c.id;
    } else {
      EXPECT_EQ(l, r) << c.id << ": alternating";
    }
    EXPECT_EQ(l + r, test::caption_count(c)) << c.id << ": " << c.captions[0].text;
  }
}

TEST(SyntheticText, ArmRaisesGoWhereSaid) {
  for (const RawClip& c : family("raise_arms")) {
    const bool overhead = test::captions_say(c, "head") || test::captions_say(c, "up with");
    // Overhead: both wrists above the head; sideways: wrists far apart at shoulder height.
    auto up = [&](int64_t t) {
      return overhead ? std::min(joint_at(c, t, 20)[1], joint_at(c, t, 21)[1]) > joint_at(c, t, 15)[1]
                      : std::fabs(joint_at(c, t, 20)[0] - joint_at(c, t, 21)[0]) +
                                std::fabs(joint_at(c, t, 20)[2] - joint_at(c, t, 21)[2]) > 1.2;
    };
    EXPECT_EQ(test::count_runs(c, up), test::caption_count(c)) << c.id << ": " << c.captions[0].text;
  }
}

// The framing adds uncaptioned lead-ins and tails around the very same action: every
// action frame and caption is unchanged, and the first and last poses of clips that say
// the same thing now differ, so a pose condition carries what the text cannot.
TEST(SyntheticFraming, LeadInsAndTailsSurroundTheUnchangedAction) {
  SyntheticOptions plain, framed;
  plain.clips_per_family = framed.clips_per_family = 24;
  plain.framing = 0;
  framed.framing = 0.75;
  int with_lead = 0, with_tail = 0;
  double spread_plain = 0, spread_framed = 0;
  std::vector<RawClip> a_all, b_all;
  for (int k = 0; k < 240; k += 3) {
    const RawClip a = synthetic_clip(plain, k), b = synthetic_clip(framed, k);
    ASSERT_EQ(a.captions.size(), b.captions.size()) << a.id;
    for (size_t i = 0; i < a.captions.size(); ++i) EXPECT_EQ(a.captions[i].text, b.captions[i].text);
    ASSERT_GE(b.frames, a.frames) << a.id;
    // The action's frames appear unchanged at some offset.
    int64_t offset = -1;
    for (int64_t o = 0; o + a.frames <= b.frames && offset < 0; ++o)
      if (std::equal(a.positions.begin(), a.positions.end(), b.positions.begin() + o * 66)) offset = o;
    ASSERT_GE(offset, 0) << a.id;
    with_lead += offset > 0;
    with_tail += offset + a.frames < b.frames;
    a_all.push_back(a);
    b_all.push_back(b);
  }
  EXPECT_GT(with_lead, 40);  // of 80 clips, ~75% framed at each end
  EXPECT_GT(with_tail, 40);
  EXPECT_LT(with_lead, 75);
  // First poses, root-relative: pairwise spread within each family.
  auto first_pose_distance = [](const RawClip& x, const RawClip& y) {
    double d = 0;
    for (int j = 1; j < 22; ++j)
      for (int a = 0; a < 3; ++a) {
        const double u = joint_at(x, 0, j)[a] - joint_at(x, 0, 0)[a], v = joint_at(y, 0, j)[a] - joint_at(y, 0, 0)[a];
        if (a != 1) continue;  // height profile: free of the random heading
        d += (u - v) * (u - v);
      }
    return std::sqrt(d);
  };
  int pairs = 0;
  for (size_t i = 0; i < a_all.size(); ++i)
    for (size_t j = i + 1; j < a_all.size(); ++j)
      if (a_all[i].id.substr(0, 4) == a_all[j].id.substr(0, 4)) {
        spread_plain += first_pose_distance(a_all[i], a_all[j]);
        spread_framed += first_pose_distance(b_all[i], b_all[j]);
        ++pairs;
      }
  ASSERT_GT(pairs, 0);
  EXPECT_GT(spread_framed, 2 * spread_plain) << spread_framed / pairs << " vs " << spread_plain / pairs;
}

}  // namespace
}  // namespace mg
