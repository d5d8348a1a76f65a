// Logging as a user meets it: dated lines; each stage appends to
// <work_dir>/logs/<stage>.log (pipeline run: logs/pipeline.log for the runner); the level
// from --log-level over SPDLOG_LEVEL over run.log_level, and an invalid one is refused.
#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "tests/pipeline_cli/cli_test_util.h"

namespace mg {
namespace {

class CliLogging : public ::testing::Test {
 protected:
  test::CommandResult cli(const std::string& args, const std::string& env = "") {
    return test::motiongpt_in(dir_.path(), args, env);
  }
  test::TempDir dir_{"cli_logging"};
};

TEST_F(CliLogging, StageLogsDatedLinesToItsFileAppending) {
  const std::string cfg = test::write_tiny_config(dir_.path(), "run");
  auto first = cli("prepare " + cfg);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_TRUE(test::has_dated_log_line(first.output)) << first.output;
  // A failing invocation appends too, with the error that ended it.
  auto second = cli("prepare " + cfg + " --set data.source=kit --set data.root=" + dir_ / "nothing");
  ASSERT_EQ(second.exit_code, 2) << second.output;
  const std::string log = read_file(dir_ / "run/logs/prepare.log");
  EXPECT_TRUE(test::has_dated_log_line(log)) << log;
  EXPECT_EQ(test::count_of(log, "prepare: motiongpt "), 2u) << log;
  EXPECT_NE(log.find("motiongpt: error:"), std::string::npos) << log;
  EXPECT_NE(log.find("nothing"), std::string::npos) << log;
}

TEST_F(CliLogging, PipelineRunLogsTheRunnerAndEachStage) {
  auto r = cli("pipeline run " + test::write_tiny_config(dir_.path(), "run") + " --to prepare");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string runner = read_file(dir_ / "run/logs/pipeline.log");
  EXPECT_NE(runner.find("prepare: running"), std::string::npos) << runner;
  EXPECT_NE(runner.find("prepare: done"), std::string::npos) << runner;
  const std::string stage = read_file(dir_ / "run/logs/prepare.log");
  EXPECT_NE(stage.find("prepare: motiongpt "), std::string::npos) << stage;
  EXPECT_EQ(stage.find("prepare: running"), std::string::npos) << "runner lines belong to pipeline.log\n" << stage;
}

// evaluator-import without --weights logs its start line (info) and fails at once: what
// is printed shows the level in force.
TEST_F(CliLogging, LevelFromFlagOverEnvironmentOverConfig) {
  const std::string quiet = test::write_tiny_config(dir_.path(), "quiet", "  log_level: warn\n");
  const std::string info = test::write_tiny_config(dir_.path(), "loud");
  auto logs_info = [](const test::CommandResult& r) { return r.output.find("evaluator-import: motiongpt ") != std::string::npos; };
  auto run = [&](const std::string& cfg, const std::string& flags, const std::string& env) {
    auto r = cli("evaluator-import " + cfg + " " + flags, env);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("missing --weights"), std::string::npos) << r.output;
    return r;
  };
  EXPECT_TRUE(logs_info(run(info, "", "")));
  EXPECT_FALSE(logs_info(run(quiet, "", "")));
  EXPECT_TRUE(logs_info(run(quiet, "", "SPDLOG_LEVEL=info")));
  EXPECT_FALSE(logs_info(run(info, "", "SPDLOG_LEVEL=error")));
  EXPECT_TRUE(logs_info(run(info, "--log-level info", "SPDLOG_LEVEL=error")));
  EXPECT_FALSE(logs_info(run(info, "--log-level=warn", "")));
  // Before the command, too.
  auto lead = cli("--log-level warn evaluator-import " + info);
  EXPECT_EQ(lead.exit_code, 2) << lead.output;
  EXPECT_EQ(lead.output.find("evaluator-import: motiongpt "), std::string::npos) << lead.output;
}

TEST_F(CliLogging, InvalidLevelIsRefusedNamingItsSource) {
  const std::string cfg = test::write_tiny_config(dir_.path(), "run");
  auto flag = cli("config show " + cfg + " --log-level loud");
  EXPECT_EQ(flag.exit_code, 2) << flag.output;
  EXPECT_NE(flag.output.find("--log-level"), std::string::npos) << flag.output;
  EXPECT_NE(flag.output.find("'loud'"), std::string::npos) << flag.output;
  auto env = cli("config show " + cfg, "SPDLOG_LEVEL=loud");
  EXPECT_EQ(env.exit_code, 2) << env.output;
  EXPECT_NE(env.output.find("SPDLOG_LEVEL"), std::string::npos) << env.output;
  auto lm = cli("lm --model m --ids 1 --log-level loud");
  EXPECT_EQ(lm.exit_code, 2) << lm.output;
  EXPECT_NE(lm.output.find("--log-level"), std::string::npos) << lm.output;
}

}  // namespace
}  // namespace mg
