// `motiongpt generate` does what its flags say or refuses (exit 2, naming the flag):
// one of --text (or --task alone for the tasks without a caption), --prompts,
// --from-split, and only the flags of that mode, with valid values. The checks come before any file is read, so no run is needed here.
#include <gtest/gtest.h>

#include "tests/pipeline_cli/cli_test_util.h"

namespace mg {
namespace {

class CliGenerate : public ::testing::Test {
 protected:
  void SetUp() override { config_ = test::write_tiny_config(dir_.path(), "gen"); }
  void expect_refused(const std::string& flags, const std::vector<std::string>& words) {
    SCOPED_TRACE(flags);
    auto r = test::motiongpt_in(dir_.path(), "generate " + config_ + " " + flags);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    for (const auto& w : words) EXPECT_NE(r.output.find(w), std::string::npos) << "'" << w << "' not in:\n" << r.output;
  }
  test::TempDir dir_{"cli_generate"};
  std::string config_;
};

TEST_F(CliGenerate, ExactlyOneModeIsGiven) {
  expect_refused("", {"nothing to generate", "--from-split"});
  expect_refused("--task init --codes 3", {"--text", "--task init needs a motion description"});
  expect_refused("--task m2t --codes 3 --from-split", {"--task and --from-split exclude each other"});
  expect_refused("--text 'a person waves' --from-split", {"--text and --from-split exclude each other"});
  expect_refused("--prompts p.jsonl --from-split", {"exclude each other"});
}

TEST_F(CliGenerate, InvalidTaskIsRefused) {
  expect_refused("--text 'a person waves' --task bogus", {"--task", "unknown task 'bogus'", "inbetween"});
}

TEST_F(CliGenerate, FlagsOfTheTextModeAreRefusedInTheOthers) {
  for (const std::string mode : {"--from-split", "--prompts p.jsonl"})
    for (const std::string flag : {"--codes 3", "--motion m.npy", "--frames 0", "--name x"})
      expect_refused(mode + " " + flag, {flag.substr(0, flag.find(' ')), "applies only with --text"});
}

TEST_F(CliGenerate, ConditionMatchesTheTask) {
  expect_refused("--text 'a person waves' --codes 3", {"--codes", "--task t2m takes none"});
  expect_refused("--text 'a person waves' --motion m.npy", {"--motion", "--task t2m takes none"});
  expect_refused("--text 'a person waves' --task init", {"--task", "needs a pose condition"});
  expect_refused("--text 'a person waves' --task init --codes 3 --motion m.npy", {"exclude each other"});
  expect_refused("--text 'a person waves' --task key --codes 3 --frames 0", {"--frames", "only with --motion"});
  expect_refused("--text ''", {"--text", "is empty"});
}

// m2t captions a motion: it takes the motion and no description; the text-free tasks
// take no description either.
TEST_F(CliGenerate, CaptioningTakesAMotionAndNoText) {
  expect_refused("--task m2t", {"--task", "needs the motion to caption", "--motion"});
  expect_refused("--task m2t --text 'a person waves' --codes 3", {"--text", "--task m2t takes no motion description"});
  expect_refused("--task predict_notext --text 'a person waves' --codes 3", {"--text", "takes no motion description"});
  expect_refused("--task m2t --motion m.npy --frames 0", {"--frames", "captions the whole clip"});
  test::TempDir clips("clips");
  expect_refused("--text 'a person waves' --task init --motion '" + clips.path() + "'",
                 {"--motion", "only --task m2t takes a folder"});
  expect_refused("--task m2t --motion '" + clips.path() + "' --name x", {"--name", "named after its clips"});
}

}  // namespace
}  // namespace mg
