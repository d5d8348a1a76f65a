// `pipeline run` gives a stage the OpenMP wait policy of its own work
// (trainer/runtime/launch_defaults/omp_defaults.h): vqvae-train runs in a process of its
// own, whose libgomp spins (libgomp's default), while the pipeline's own process and its
// other stages sleep (PASSIVE); the trained weights are the same bytes as those of the
// stage run inside the pipeline's process, which is what a policy the user set gives.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/atomic_file.h"
#include "tests/common/test_env.h"
#include "tests/pipeline_cli/cli_test_util.h"

namespace mg {
namespace {
namespace fs = std::filesystem;

TEST(StageProcess, VqvaeTrainRunsWithItsOwnWaitPolicyAndTrainsTheSameWeights) {
  test::TempDir dir("stageproc");
  const std::string cfg = test::write_tiny_config(
      dir.path(), "w", "  seed: 9\n  threads: 2\n",
      "vqvae:\n  model: {nb_code: 32, code_dim: 16, width: 16, depth: 1}\n"
      "  train: {steps: 40, batch: 8, window: 32, warmup_steps: 5, milestones: [30], log_every: 10,"
      " val_every: 0, checkpoint_every: 100}\n");
  const std::string weights = dir / "w/vqvae/vqvae.safetensors";
  const std::string run = " OMP_DISPLAY_ENV=VERBOSE " + test::motiongpt_bin() + " pipeline run " + cfg +
                          " --to vqvae-train 2>&1";

  test::CommandResult own = test::run_command("env -u OMP_WAIT_POLICY -u MG_OMP_WAIT_POLICY_DEFAULTED" + run);
  ASSERT_EQ(own.exit_code, 0) << own.output;
  EXPECT_NE(own.output.find("vqvae-train: in a process of its own"), std::string::npos) << own.output;
  // The pipeline's libgomp report, then the stage process's.
  EXPECT_EQ(test::count_of(own.output, "GOMP_SPINCOUNT = '0'"), 1u) << own.output;
  EXPECT_EQ(test::count_of(own.output, "GOMP_SPINCOUNT = '300000'"), 1u) << own.output;
  EXPECT_TRUE(fs::exists(dir / "w/.stamps/vqvae-train.json"));
  EXPECT_TRUE(fs::exists(dir / "w/logs/vqvae-train.config.yaml"));
  const std::string trained = read_file(weights);

  fs::remove_all(dir / "w");
  test::CommandResult user = test::run_command("env -u MG_OMP_WAIT_POLICY_DEFAULTED OMP_WAIT_POLICY=PASSIVE" + run);
  ASSERT_EQ(user.exit_code, 0) << user.output;
  EXPECT_EQ(user.output.find("in a process of its own"), std::string::npos) << user.output;
  EXPECT_EQ(test::count_of(user.output, "GOMP_SPINCOUNT = '0'"), 1u) << user.output;
  EXPECT_EQ(test::count_of(user.output, "GOMP_SPINCOUNT = '300000'"), 0u) << user.output;
  EXPECT_TRUE(read_file(weights) == trained) << "the weights differ from those trained in a process of their own";
}

}  // namespace
}  // namespace mg
