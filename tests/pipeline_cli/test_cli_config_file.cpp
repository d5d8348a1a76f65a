// The config FILE of a command: a positional FILE means exactly --config FILE for every
// command that takes a config; a second or conflicting file, an extra argument, or a
// config given to a command that takes none is refused (exit 2) naming them; every
// shipped config loads.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/atomic_file.h"
#include "tests/pipeline_cli/cli_test_util.h"

namespace mg {
namespace {

// Every command that reads a config (`motiongpt --help` lists them).
const char* const kConfigCommands[] = {"prepare", "vqvae-train", "tokenize", "instruct", "base-lm",
                                       "finetune", "generate", "evaluate", "config-show", "vqvae-import",
                                       "decode", "export", "evaluator-import", "merge"};

class CliConfigFile : public ::testing::Test {
 protected:
  void SetUp() override {
    // A config with a typo: loading it is an error naming run.sed, so a command that
    // names run.sed read this file (and one that ignored it would run the demo).
    write_file_atomically(dir_ / "typo.yaml", "run:\n  sed: 1\n");
    write_file_atomically(dir_ / "other.yaml", "run:\n  seed: 2\n");
  }
  test::CommandResult cli(const std::string& args) { return test::motiongpt_in(dir_.path(), args); }
  void expect_refused(const test::CommandResult& r, const std::vector<std::string>& words) {
    EXPECT_EQ(r.exit_code, 2) << r.output;
    for (const auto& w : words) EXPECT_NE(r.output.find(w), std::string::npos) << "'" << w << "' not in:\n" << r.output;
  }
  test::TempDir dir_{"cli_config_file"};
};

TEST_F(CliConfigFile, PositionalFileIsTheConfigOfEveryCommand) {
  for (const char* cmd : kConfigCommands) {
    SCOPED_TRACE(cmd);
    expect_refused(cli(std::string(cmd) + " typo.yaml"), {"typo.yaml", "run.sed"});
    expect_refused(cli(std::string(cmd) + " --config typo.yaml"), {"typo.yaml", "run.sed"});
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ / "runs")) << "a command ran on the embedded demo config";
}

TEST_F(CliConfigFile, ConfigShowPrintsThePositionalFile) {
  const std::string kit = test::source_dir() + "/configs/kit.yaml";
  for (const std::string cmd : {"config-show ", "config show ", "config show --config "}) {
    SCOPED_TRACE(cmd);
    auto r = cli(cmd + kit + " --section data");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("# resolved from " + kit), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("source: kit\n"), std::string::npos) << r.output;
  }
  auto same = cli("config-show " + kit + " --config " + kit + " --section data");
  EXPECT_EQ(same.exit_code, 0) << "the same file twice is one file\n" << same.output;
}

// Every config the project ships loads: its keys exist and their values pass the checks.
TEST_F(CliConfigFile, EveryShippedConfigLoads) {
  int found = 0;
  for (const auto& e : std::filesystem::directory_iterator(test::source_dir() + "/configs")) {
    if (e.path().extension() != ".yaml") continue;
    ++found;
    const auto r = cli("config show " + e.path().string());
    EXPECT_EQ(r.exit_code, 0) << e.path() << "\n" << r.output;
  }
  EXPECT_GE(found, 4);  // demo, humanml3d, kit, dryrun_humanml3d
}

TEST_F(CliConfigFile, TwoConfigFilesAreRefusedNamingBoth) {
  expect_refused(cli("prepare --config typo.yaml --config other.yaml"), {"--config given twice", "typo.yaml", "other.yaml"});
  expect_refused(cli("config show --config other.yaml typo.yaml"), {"two config files", "typo.yaml", "other.yaml"});
  expect_refused(cli("pipeline run other.yaml --config typo.yaml"), {"typo.yaml", "other.yaml"});
  expect_refused(cli("finetune other.yaml typo.yaml"), {"unexpected argument 'typo.yaml'", "other.yaml"});
  expect_refused(cli("pipeline run other.yaml typo.yaml"), {"unexpected argument 'typo.yaml'"});
}

TEST_F(CliConfigFile, CommandWithoutConfigRefusesOne) {
  expect_refused(cli("lm other.yaml --model m --ids 1"), {"lm", "unexpected argument 'other.yaml'"});
  expect_refused(cli("lm --config other.yaml --model m --ids 1"), {"lm", "--config"});
  expect_refused(cli("lm --set run.seed=3 --model m --ids 1"), {"lm", "--set"});
}

TEST_F(CliConfigFile, FlagGivenTwiceOrWithAStrayValueIsRefused) {
  expect_refused(cli("generate other.yaml --text a --text b"), {"--text given twice"});
  expect_refused(cli("pipeline run other.yaml --force=yes"), {"--force takes no value"});
  expect_refused(cli("export other.yaml --log-level info --log-level warn"), {"--log-level given twice"});
}

}  // namespace
}  // namespace mg
