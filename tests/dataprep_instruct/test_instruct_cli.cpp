// `motiongpt instruct` through the CLI: --show N prints examples and writes nothing, a
// run writes the file, bad input and a bad task list exit 2 with the reason.
#include <filesystem>
#include <fstream>

#include "tests/common/test_env.h"
#include "tests/dataprep_instruct/instruct_test_data.h"

namespace mg {
namespace {

class InstructCli : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(test::motiongpt_bin())) GTEST_SKIP() << "motiongpt not built";
    if (test::fixtures_dir().empty()) GTEST_SKIP() << "shared fixtures not found";
    paths_ = test::write_instruct_data(test::make_instruct_data(12), dir_.path());
    std::ofstream(dir_ / "config.yaml")
        << "run:\n  work_dir: " << dir_.path() << "\n  seed: 5\n"
        << "instruct:\n  codes: codes.h5\n  motions: motions.h5\n  tokenizer: " << paths_.tokenizer
        << "\n  min_span_codes: 3\n";
  }
  test::CommandResult cli(const std::string& args) {
    return test::run_command(test::motiongpt_bin() + " instruct --config " + (dir_ / "config.yaml") + " " + args);
  }
  test::TempDir dir_;
  InstructPaths paths_;
};

TEST_F(InstructCli, ShowPrintsExamplesAndWritesNothing) {
  test::CommandResult r = cli("--show 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("=== example 1/2: split train, task t2m"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("=== example 2/2: split train, task init"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("### Response:"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir_ / "instructions.h5"));
}

TEST_F(InstructCli, RunWritesFileAndStats) {
  test::CommandResult r = cli("");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir_ / "instructions.h5"));
  EXPECT_TRUE(std::filesystem::exists(dir_ / "instructions.stats.json"));
  EXPECT_EQ(read_instructions(dir_ / "instructions.h5").seed, 5);
}

TEST_F(InstructCli, BadInputExitsTwo) {
  test::CommandResult r = cli("--set instruct.tokenizer=motions.h5");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not a SentencePiece model"), std::string::npos) << r.output;
  r = cli("--set 'instruct.tasks=[t2m,dance]'");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("instruct.tasks"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "instructions.h5"));
}

}  // namespace
}  // namespace mg
