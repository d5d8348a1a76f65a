// A finished fine-tuning run whose base model is then re-made (same shapes, other
// weights: base_lm.seed) must not be taken as up to date by its own checkpoint: the
// resume is refused naming base_model, and a new output folder trains the adapter anew
// on the new base.
#include <gtest/gtest.h>

#include "core/atomic_file.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

TEST(PipelineFinetuneBase, ARemadeBaseRefusesTheOldCheckpoint) {
  test::TempDir dir("fbase");
  const std::string work = dir / "run", cfg = dir / "base.yaml";
  write_file_atomically(cfg,
      "run: {name: t, work_dir: " + work + ", seed: 3, threads: 1}\n"
      "data: {source: synthetic, synthetic: {clips_per_family: 6}}\n"
      "vqvae:\n"
      "  model: {nb_code: 32, code_dim: 16, width: 16, depth: 1}\n"
      "  train: {steps: 20, batch: 8, window: 32, warmup_steps: 5, milestones: [15], log_every: 10,"
      " val_every: 0, checkpoint_every: 100}\n"
      "instruct: {train_tokenizer: true, tokenizer_vocab_size: 400, tokenizer_code_pieces: true, tasks: [t2m]}\n"
      "base_lm: {create: true, hidden_size: 32, intermediate_size: 64, layers: 1, heads: 2, kv_heads: 1}\n"
      "model: {dir: base_lm}\n"
      "lora: {rank: 4, alpha: 8}\n"
      "finetune: {ranks: 1, steps: 6, global_batch: 4, micro_batch: 4, warmup_steps: 1, val_every: 0,"
      " log_every: 3, checkpoint_every: 0}\n");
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
