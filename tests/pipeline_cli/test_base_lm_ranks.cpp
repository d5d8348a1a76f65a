// `base-lm` with base_lm.ranks 2 re-executes itself under mpirun (as finetune does): both
// ranks pretrain, rank 0 writes the one model folder (the ranks' config.yaml kept out of
// it), and the run reaches the losses of a one-process run to float rounding
// (trainer_base_lm.mpi_pretrain compares the weights).
#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "core/atomic_file.h"
#include "tests/common/test_env.h"
#include "tests/pipeline_cli/cli_test_util.h"

namespace mg {
namespace {

// The first and last pretraining losses of a base-lm log ("loss 6.949 -> 1.707").
std::pair<double, double> losses(const std::string& log) {
  std::smatch m;
  if (!std::regex_search(log, m, std::regex(R"(loss ([0-9.]+) -> ([0-9.]+))"))) return {-1, -1};
  return {std::stod(m[1]), std::stod(m[2])};
}

TEST(BaseLmRanks, TwoRanksUnderMpirunPretrainTheModelOneProcessDoes) {
  test::TempDir dir("blranks");
  const std::string one = dir / "one", two = dir / "two", cfg = dir / "base.yaml";
  test::write_tiny_lm_config(cfg, one, "t2m", "steps: 2");
  auto r = test::run_command(test::motiongpt_bin() + " pipeline run " + cfg + " --to instruct 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::filesystem::copy(one, two, std::filesystem::copy_options::recursive);
  const std::string base_lm = test::motiongpt_bin() + " base-lm " + cfg +
                              " --set base_lm.pretrain_steps=8 --set base_lm.pretrain_batch=8"
                              " --set base_lm.pretrain_micro_batch=2 --set base_lm.pretrain_warmup=2";
  r = test::run_command(base_lm + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = test::run_command("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + base_lm +
                        " --set run.work_dir=" + two + " --set base_lm.ranks=2 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string log1 = read_file(one + "/logs/base-lm.log"), log2 = read_file(two + "/logs/base-lm.log");
  EXPECT_NE(log1.find("pretrained 8 steps on 1 rank in"), std::string::npos) << log1;
  EXPECT_NE(log2.find("launching 2 ranks"), std::string::npos) << log2;
  EXPECT_NE(log2.find("[r0] base-lm: pretrained 8 steps on 2 ranks in"), std::string::npos) << log2;
  // The ranks' config goes beside the logs: the model's folder keeps the HF layout.
  EXPECT_TRUE(std::filesystem::exists(two + "/logs/base-lm.config.yaml"));
  EXPECT_FALSE(std::filesystem::exists(two + "/base_lm/config.yaml"));
  for (const char* f : {"config.json", "model.safetensors", "tokenizer.model"})
    EXPECT_EQ(std::filesystem::file_size(one + "/base_lm/" + f), std::filesystem::file_size(two + "/base_lm/" + f)) << f;
  const auto [first1, last1] = losses(log1);
  const auto [first2, last2] = losses(log2);
  ASSERT_GT(first1, 0) << log1;
  EXPECT_NEAR(first2, first1, 2e-3) << log2;  // printed to 3 decimals
  EXPECT_NEAR(last2, last1, 2e-3 + 1e-3 * last1) << log2;
  EXPECT_LT(last1, first1);
}

}  // namespace
}  // namespace mg
