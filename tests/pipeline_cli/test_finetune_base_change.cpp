// A finished fine-tuning run whose base model is then re-made (same shapes, other
// weights: base_lm.seed) must not be taken as up to date by its own checkpoint: the
// resume is refused naming base_model, and a new output folder trains the adapter anew
// on the new base.
#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "tests/common/test_env.h"
#include "tests/pipeline_cli/cli_test_util.h"

namespace mg {
namespace {

TEST(PipelineFinetuneBase, ARemadeBaseRefusesTheOldCheckpoint) {
  test::TempDir dir("fbase");
  const std::string work = dir / "run", cfg = dir / "base.yaml";
  test::write_tiny_lm_config(cfg, work, "t2m",
                             "ranks: 1, steps: 6, global_batch: 4, micro_batch: 4, warmup_steps: 1, val_every: 0,"
                             " log_every: 3, checkpoint_every: 0");
  const std::string run = test::motiongpt_bin() + " pipeline run " + cfg + " --to finetune";
  const std::string adapter = work + "/finetune/adapter/adapter_model.safetensors";
  auto r = test::run_command(run + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string first = read_file(adapter);

  r = test::run_command(run + " --set base_lm.seed=11 2>&1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("cannot resume: the settings changed: checkpoint has 'base_model: "), std::string::npos) << r.output;
  EXPECT_EQ(read_file(adapter), first);

  // The hint's way out: start over in a new output folder (the old run stays as it was).
  r = test::run_command(run + " --set base_lm.seed=11 --set finetune.output=finetune_new 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(read_file(work + "/finetune_new/adapter/adapter_model.safetensors"), first);
  EXPECT_EQ(read_file(adapter), first);
}

}  // namespace
}  // namespace mg
