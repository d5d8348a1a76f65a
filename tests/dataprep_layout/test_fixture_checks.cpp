// Checks C-22 (split lists), C-23 (caption file) and C-24 (KIT annotations) of
// docs/motion-representation.md#checks, on the real fixtures, through the layout readers.
#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <set>

#include "dataprep/layout/caption_file.h"
#include "dataprep/layout/kit_annotations.h"
#include "dataprep/layout/split_lists.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

using IdSet = std::set<std::string>;

IdSet as_set(const std::vector<std::string>& v) { return IdSet(v.begin(), v.end()); }

IdSet set_union(const IdSet& a, const IdSet& b) {
  IdSet u = a;
  u.insert(b.begin(), b.end());
  return u;
}

size_t mirrored(const std::vector<std::string>& ids) {
  return size_t(std::count_if(ids.begin(), ids.end(), [](const std::string& s) { return s[0] == 'M'; }));
}

// Every base id has its M twin in the same list and vice versa.
void expect_twins(const std::vector<std::string>& ids, const std::string& name) {
  IdSet s = as_set(ids);
  for (const std::string& id : ids) {
    std::string twin = id[0] == 'M' ? id.substr(1) : "M" + id;
    EXPECT_TRUE(s.count(twin)) << name << ": " << id << " without " << twin;
  }
}

struct Counts {
  size_t train, train_m, val, val_m, test, test_m, train_val, train_val_m;
};

void check_c22(const std::string& root, const Counts& n, const std::regex& id_pattern, bool has_all) {
  auto splits = read_split_lists(root);  // also rejects duplicates and overlaps
  const auto& train = splits.at("train");
  const auto& val = splits.at("val");
  const auto& test = splits.at("test");
  EXPECT_EQ(train.size(), n.train);
  EXPECT_EQ(mirrored(train), n.train_m);
  EXPECT_EQ(val.size(), n.val);
  EXPECT_EQ(mirrored(val), n.val_m);
  EXPECT_EQ(test.size(), n.test);
  EXPECT_EQ(mirrored(test), n.test_m);
  std::vector<std::string> train_val = read_id_list(root + "/train_val.txt");
  EXPECT_EQ(train_val.size(), n.train_val);
  EXPECT_EQ(mirrored(train_val), n.train_val_m);
  EXPECT_EQ(as_set(train_val), set_union(as_set(train), as_set(val)));
  if (has_all) {
    std::vector<std::string> all = read_id_list(root + "/all.txt");
    EXPECT_EQ(all.size(), train.size() + val.size() + test.size());
    EXPECT_EQ(as_set(all), set_union(set_union(as_set(train), as_set(val)), as_set(test)));
  }
  const std::vector<const std::vector<std::string>*> lists{&train, &val, &test, &train_val};
  for (const auto* list : lists)
    for (const std::string& id : *list) EXPECT_TRUE(std::regex_match(id, id_pattern)) << id;
  expect_twins(train, "train");
  expect_twins(val, "val");
  expect_twins(test, "test");
}

TEST(FixtureChecks, C22_HumanML3DSplitLists) {
  MG_REQUIRE_FIXTURES();
  check_c22(test::fixture("humanml3d"), {23384, 11692, 1460, 730, 4384, 2192, 24844, 12422},
            std::regex("M?[0-9]{6}"), true);
}

TEST(FixtureChecks, C22_KitSplitLists) {
  MG_REQUIRE_FIXTURES();
  check_c22(test::fixture("kit"), {4888, 2444, 300, 150, 830, 415, 5188, 2594},
            std::regex("M?[0-9]{5}"), false);
}

TEST(FixtureChecks, C23_CaptionFile000000) {
  MG_REQUIRE_FIXTURES();
  std::vector<Caption> c = read_caption_file(test::fixture("humanml3d_early_2022/texts/000000.txt"));
  ASSERT_EQ(c.size(), 4u);
  const size_t token_counts[] = {10, 15, 11, 8};
  for (size_t i = 0; i < c.size(); ++i) {
    EXPECT_EQ(c[i].start, 0.0);
    EXPECT_EQ(c[i].end, 0.0);
    EXPECT_TRUE(is_whole_clip(c[i]));
    size_t tokens = size_t(std::count(c[i].tokens.begin(), c[i].tokens.end(), ' ')) + 1;
    EXPECT_EQ(tokens, token_counts[i]) << c[i].tokens;
  }
  EXPECT_EQ(c[0].text, "a man kicks something or someone with his left leg.");
  EXPECT_EQ(c[0].tokens.rfind("a/DET man/NOUN kick/VERB", 0), 0u) << c[0].tokens;
  EXPECT_EQ(c[3].text, "he is flying kick with his left leg");
}

TEST(FixtureChecks, C24_KitAnnotations) {
  MG_REQUIRE_FIXTURES();
  auto ann = read_kit_annotations(test::fixture("kit/tmr_kitml_annotations.json"));
  EXPECT_EQ(ann.size(), 5766u);
  size_t captions = 0, base = 0;
  double shortest = 1e9, longest = 0;
  for (const auto& [id, a] : ann) {
    captions += a.captions.size();
    base += id[0] != 'M';
    shortest = std::min(shortest, a.duration);
    longest = std::max(longest, a.duration);
    // Every span is [0, duration], which the reader stores as the whole-clip marker.
    for (const Caption& c : a.captions) EXPECT_TRUE(is_whole_clip(c)) << id;
  }
  EXPECT_EQ(captions, 12164u);
  EXPECT_EQ(base, 2883u);
  EXPECT_DOUBLE_EQ(shortest, 0.73);
  EXPECT_DOUBLE_EQ(longest, 89.458);
  EXPECT_EQ(ann.at("00001").path, "KIT/4/WalkingStraightForward01_poses");
  EXPECT_EQ(ann.at("00001").captions.at(0).text, "A person is walking forwards.");
  // 252 of the 6018 split ids have no annotation (docs/motion-representation.md#dataset-layout).
  auto splits = read_split_lists(test::fixture("kit"));
  size_t listed = 0, absent = 0;
  for (const auto& [name, ids] : splits)
    for (const std::string& id : ids) {
      ++listed;
      absent += ann.count(id) == 0;
    }
  EXPECT_EQ(listed, 6018u);
  EXPECT_EQ(absent, 252u);
}

}  // namespace
}  // namespace mg
