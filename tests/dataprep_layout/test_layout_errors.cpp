// The layout readers on hand-made bad input: each error names the file, the field and
// the line.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "dataprep/layout/caption_file.h"
#include "dataprep/layout/file_probe.h"
#include "dataprep/layout/kit_annotations.h"
#include "dataprep/layout/split_lists.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

void put(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

#define EXPECT_CONTAINS(hay, needle) EXPECT_NE(std::string(hay).find(needle), std::string::npos) << (hay)

TEST(CaptionFile, ParsesFieldsSpansAndNan) {
  Caption c = parse_caption_line("a man jumps.#a/DET man/NOUN jump/VERB#1.5#nan\r\n", "t.txt", 1);
  EXPECT_EQ(c.text, "a man jumps.");
  EXPECT_EQ(c.tokens, "a/DET man/NOUN jump/VERB");
  EXPECT_EQ(c.start, 1.5);
  EXPECT_EQ(c.end, 0.0);  // nan -> 0.0
  Caption d = parse_caption_line("x#y#0.0#0.0", "t.txt", 1);
  EXPECT_TRUE(is_whole_clip(d));
}

TEST(CaptionFile, RowSpansTruncateAndClamp) {
  Caption c{"x", "", 0.35, 3.5};
  RowSpan s = caption_rows(c, 20.0, 60);
  EXPECT_EQ(s.begin, 7);   // 0.35 * 20 rounds to exactly 7.0 in double
  EXPECT_EQ(s.end, 60);    // 70 clamped to the 60 rows
  EXPECT_EQ(caption_rows(Caption{"x", "", 0.0, 0.0}, 20.0, 60).length(), 60);
  RowSpan kit = caption_rows(Caption{"x", "", 2.3, 4.35}, 12.5, 100);
  EXPECT_EQ(kit.begin, 28);  // 2.3 * 12.5 = 28.749999999999996 truncates to 28
  EXPECT_EQ(kit.end, 54);    // 4.35 * 12.5 = 54.37499999999999
  EXPECT_EQ(caption_rows(Caption{"x", "", 2.0, 1.0}, 20, 100).length(), 0);
}

TEST(CaptionFile, MissingFieldsNameFileAndLine) {
  test::TempDir dir("layout");
  put(dir / "000001.txt", "a person walks.#a/DET#0.0#0.0\n\nsecond line without spans#tok\n");
  std::string e = test::error_of([&] { read_caption_file(dir / "000001.txt"); });
  EXPECT_CONTAINS(e, "000001.txt: row 3: expected 4 '#'-separated fields (caption#tokens#start#end), got 2");
  EXPECT_CONTAINS(test::error_of([] { parse_caption_line("a#b#zero#0.0", "f.txt", 9); }),
                  "f.txt: start: row 9: 'zero' is not a number of seconds");
  EXPECT_CONTAINS(test::error_of([] { parse_caption_line("a#b#0.0#-1", "f.txt", 2); }), "f.txt: end: row 2:");
  EXPECT_CONTAINS(test::error_of([] { parse_caption_line(" #b#0.0#0.0", "f.txt", 4); }),
                  "f.txt: caption: row 4: empty caption");
  EXPECT_CONTAINS(test::error_of([] { parse_caption_line("a#b#c#0.0#0.0", "f.txt", 1); }), "got 5");
}

TEST(SplitLists, ToleratesCrlfAndBlankLines) {
  test::TempDir dir("layout");
  put(dir / "l.txt", "000001\r\n\n  M000001 \n000002");
  EXPECT_EQ(read_id_list(dir / "l.txt"), (std::vector<std::string>{"000001", "M000001", "000002"}));
}

TEST(SplitLists, RejectsDuplicatesOverlapsBadIdsAndMissingLists) {
  test::TempDir dir("layout");
  put(dir / "train.txt", "000001\n000002\n000001\n");
  EXPECT_CONTAINS(test::error_of([&] { read_id_list(dir / "train.txt"); }), "train.txt: row 3: id '000001' is listed twice");
  put(dir / "train.txt", "000001\n000 002\n");
  EXPECT_CONTAINS(test::error_of([&] { read_id_list(dir / "train.txt"); }), "row 2: '000 002' is not a clip id");
  put(dir / "train.txt", "000001\n000002\n");
  put(dir / "val.txt", "000003\n");
  EXPECT_CONTAINS(test::error_of([&] { read_split_lists(dir.path()); }), "test.txt: missing split list");
  put(dir / "test.txt", "000002\n");
  EXPECT_CONTAINS(test::error_of([&] { read_split_lists(dir.path()); }),
                  "test.txt: id '000002' is in both train.txt and test.txt");
}

TEST(FileProbe, TellsMissingFromUnreadable) {
  test::TempDir dir("layout");
  put(dir / "ok.npy", "x");
  std::filesystem::create_directory(dir / "dir.npy");
  std::filesystem::create_symlink(dir / "nowhere.npy", dir / "dangling.npy");
  EXPECT_EQ(probe_file(dir / "ok.npy").state, FilePresence::Regular);
  EXPECT_EQ(probe_file(dir / "absent.npy").state, FilePresence::Missing);
  EXPECT_EQ(probe_file(dir / "dir.npy").state, FilePresence::Unreadable);
  EXPECT_EQ(probe_file(dir / "dangling.npy").reason, "dangling symlink");
  EXPECT_CONTAINS(test::error_of([&] { require_readable_file(dir / "dir.npy"); }), "dir.npy: cannot be read: is a directory");
  EXPECT_CONTAINS(test::error_of([&] { list_ids_with_extension(dir.path(), ".npy"); }), "cannot be read");
  std::filesystem::remove(dir / "dir.npy");
  std::filesystem::remove(dir / "dangling.npy");
  put(dir / "b.npy", "y");
  put(dir / "notes.txt", "z");
  EXPECT_EQ(list_ids_with_extension(dir.path(), ".npy"), (std::vector<std::string>{"b", "ok"}));
  EXPECT_CONTAINS(test::error_of([&] { list_ids_with_extension(dir / "none", ".npy"); }), "no such folder");
}

TEST(KitAnnotations, SpansAndErrors) {
  test::TempDir dir("layout");
  put(dir / "a.json", R"({"00001": {"path": "KIT/4/x", "duration": 3.78, "annotations": [
      {"seg_id": "00001_0", "text": "A person walks.", "start": 0.0, "end": 3.78},
      {"seg_id": "00001_1", "text": "then turns", "start": 1.0, "end": 2.0}]}})");
  auto a = read_kit_annotations(dir / "a.json");
  ASSERT_EQ(a.at("00001").captions.size(), 2u);
  EXPECT_TRUE(is_whole_clip(a.at("00001").captions[0]));
  EXPECT_EQ(a.at("00001").captions[1].start, 1.0);
  EXPECT_EQ(a.at("00001").captions[1].end, 2.0);
  put(dir / "b.json", R"({"00001": {"path": "p", "duration": 3.0, "annotations": [{"text": "x", "start": 2.0, "end": 1.0}]}})");
  EXPECT_CONTAINS(test::error_of([&] { read_kit_annotations(dir / "b.json"); }), "b.json: 00001.annotations[0]:");
  put(dir / "c.json", R"({"00001": {"path": "p", "annotations": []}})");
  EXPECT_CONTAINS(test::error_of([&] { read_kit_annotations(dir / "c.json"); }), "c.json");
  EXPECT_CONTAINS(test::error_of([&] { read_kit_annotations(dir / "c.json"); }), "duration");
  put(dir / "d.json", R"({"00001": )");
  EXPECT_CONTAINS(test::error_of([&] { read_kit_annotations(dir / "d.json"); }), "d.json");
}

}  // namespace
}  // namespace mg
