// A full disk while fine-tuning writes its checkpoint: exit 2 with a message naming the
// file, as in every other stage (the disk is "full" through a file-size limit: writes
// past it fail with EFBIG).
#include <gtest/gtest.h>

#include "tests/common/test_env.h"
#include "tests/trainer_finetune/tiny_run.h"

namespace mg {
namespace {

TEST(FinetuneDiskFull, ACheckpointThatDoesNotFitIsExitTwoNamingTheFile) {
  test::TempDir dir;
  const test::TinySetup s = test::make_tiny_setup(dir / "setup");
  const std::string cfg = dir / "c.yaml";
  test::write_tiny_config(cfg, s, dir / "run", "  steps: 2\n  checkpoint_every: 1\n");
  // config.yaml and metrics.csv fit; the first checkpoint's adapter does not.
  test::CommandResult r =
      test::run_command_with_file_limit(test::shell_line(test::finetune_argv(1, cfg)), 16 << 10);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(".safetensors"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("File too large"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace mg
