// Bad input: motions without captions, a tokenizer that is not a SentencePiece model, a
// codes/motions pair whose hashes disagree, an empty split. Each is an mg::Error (exit 2)
// naming the file and field, and leaves no output: an older output stays untouched, no
// .partial remains, no stats file appears.
#include <filesystem>
#include <fstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/sha256.h"
#include "dataprep/instruct/instruct_stats.h"
#include "tests/common/test_env.h"
#include "tests/dataprep_instruct/instruct_test_data.h"

namespace mg {
namespace {

// Runs instruct expecting a BadInput naming `file` and `field` (a substring of what()
// when field is empty); checks nothing was written over the old output.
void expect_clean_failure(const InstructOptions& o, const InstructPaths& p, const std::string& file,
                          const std::string& field, const std::string& words) {
  write_file_atomically(p.output, "older output");
  try {
    run_instruct(o, p, 1, 2, "");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), 2) << e.what();
    EXPECT_NE(e.file_path().find(file), std::string::npos) << e.what();
    if (!field.empty()) {
      EXPECT_EQ(e.field_name(), field) << e.what();
    }
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_file(p.output), "older output");
  EXPECT_FALSE(std::filesystem::exists(partial_path(p.output)));
  EXPECT_FALSE(std::filesystem::exists(stats_path_for(p.output)));
}

TEST(InstructErrors, MotionsWithoutCaptions) {
  test::TempDir dir;
  test::InstructData d = test::make_instruct_data(10);
  d.motions.caption_text.clear();
  d.motions.caption_tokens.clear();
  d.motions.caption_motion.clear();
  d.motions.caption_start.clear();
  d.motions.caption_end.clear();
  InstructPaths p = test::write_instruct_data(d, dir.path());
  expect_clean_failure(test::test_options(), p, "motions.h5", "/captions/text", "no captions");
}

TEST(InstructErrors, TokenizerThatIsNotASentencePieceModel) {
  test::TempDir dir;
  InstructPaths p = test::write_instruct_data(test::make_instruct_data(10), dir.path());
  p.tokenizer = p.motions;  // an HDF5 file
  expect_clean_failure(test::test_options(), p, "motions.h5", "", "not a SentencePiece model");
  std::ofstream(dir / "tokenizer.model") << "{\"not\": \"a model\"}\n";
  p.tokenizer = dir / "tokenizer.model";
  expect_clean_failure(test::test_options(), p, "tokenizer.model", "", "not a SentencePiece model");
}

TEST(InstructErrors, CodesFromAnotherMotionsFile) {
  test::TempDir dir;
  test::InstructData d = test::make_instruct_data(10);
  InstructPaths p = test::write_instruct_data(d, dir.path());
  // Same clips, one caption changed: a different motions.h5 than the codes were made from.
  d.motions.caption_text[0] += " again";
  write_motions(p.motions, d.motions);
  expect_clean_failure(test::test_options(), p, "codes.h5", "@motions_sha256", sha256_file(p.motions));
}

TEST(InstructErrors, SplitWithoutSequences) {
  test::TempDir dir;
  test::InstructData d = test::make_instruct_data(10);
  d.codes.splits["val"].clear();
  InstructPaths p = test::write_instruct_data(d, dir.path());
  expect_clean_failure(test::test_options(), p, "codes.h5", "/splits/val", "no code sequences");
  // test is not tokenized by the reference: listing it without test codes says so.
  d = test::make_instruct_data(10);
  d.codes.splits["test"].clear();
  p = test::write_instruct_data(d, dir.path());
  InstructOptions o = test::test_options();
  o.splits = {"train", "val", "test"};
  expect_clean_failure(o, p, "codes.h5", "/splits/test", "no code sequences");
}

TEST(InstructErrors, SplitWhoseExamplesAreAllDropped) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir;
  InstructPaths p = test::write_instruct_data(test::make_instruct_data(10), dir.path());
  InstructOptions o = test::test_options();
  o.max_seq_len = 50;  // below any prompt
  expect_clean_failure(o, p, "codes.h5", "/splits/train", "has no examples");
}

TEST(InstructErrors, SplitWhoseSequencesHaveNoUsableCaption) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir;
  test::InstructData d = test::make_instruct_data(14);
  for (size_t k = 0; k < d.motions.caption_text.size(); ++k)
    for (int32_t v : d.codes.splits["val"])
      if (d.motions.caption_motion[k] == v) d.motions.caption_text[k] = "";
  InstructPaths p = test::write_instruct_data(d, dir.path());
  expect_clean_failure(test::test_options(), p, "codes.h5", "/splits/val", "without a usable caption");
}

}  // namespace
}  // namespace mg
