// The CLI as a user meets it: help, exit codes, error messages.
#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "tests/pipeline_cli/cli_test_util.h"

namespace mg {
namespace {

test::CommandResult cli(const std::string& args) {
  return test::run_command(test::motiongpt_bin() + " " + args);
}

TEST(Cli, HelpListsStagesAndExitsZero) {
  auto r = cli("--help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("pipeline run"), std::string::npos);
  EXPECT_NE(r.output.find("prepare"), std::string::npos);
  EXPECT_EQ(cli("").exit_code, 2);  // no command is a usage error
}

TEST(Cli, StageHelp) {
  auto r = cli("prepare --help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--config FILE"), std::string::npos) << r.output;
}

TEST(Cli, UnknownCommandSuggests) {
  auto r = cli("prepar --config x");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("did you mean 'prepare'"), std::string::npos) << r.output;
}

TEST(Cli, UnknownFlagAndMissingValue) {
  auto r = cli("prepare --confg x.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--config"), std::string::npos) << r.output;
  r = cli("prepare --config");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("missing value"), std::string::npos) << r.output;
}

TEST(Cli, BadConfigExitsTwoNamingKey) {
  test::TempDir dir;
  write_file_atomically(dir / "c.yaml", "run:\n  sed: 1\n");
  auto r = cli("config show " + dir / "c.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("run.sed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("run.seed"), std::string::npos) << r.output;
  r = cli("config show " + dir / "missing.yaml");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("missing.yaml"), std::string::npos) << r.output;
}

TEST(Cli, ConfigShowAppliesSet) {
  auto r = cli("config show --set run.seed=77 --section run");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("seed: 77"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("data:"), std::string::npos) << r.output;
}

TEST(Cli, PipelineUnknownStage) {
  test::TempDir dir;  // the demo config's work_dir is relative: keep it out of the build tree
  auto r = test::motiongpt_in(dir.path(), "pipeline run --to nosuchstage");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("nosuchstage"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace mg
