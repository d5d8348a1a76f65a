// Validation by generation inside `pipeline run` (finetune.eval_every) on 2 ranks: the
// check's values land in metrics.csv at exactly the check steps, within their ranges, and
// best_adapter/ holds the adapter of the best check by finetune.best_metric (ties keep the
// earlier one), as trainer_state.json records it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/atomic_file.h"
#include "core/json.h"
#include "tests/common/metrics_csv.h"
#include "tests/common/test_env.h"
#include "tests/pipeline_cli/cli_test_util.h"

namespace mg {
namespace {
namespace fs = std::filesystem;

TEST(PipelineFinetuneCheck, ChecksAreLoggedOnTheirStepsAndTheBestAdapterIsKept) {
  test::TempDir dir("fcheck");
  const std::string work = dir / "run", cfg = dir / "check.yaml";
  test::write_tiny_lm_config(cfg, work, "t2m, init, last, key",
                             "ranks: 2, steps: 12, global_batch: 4, micro_batch: 2, warmup_steps: 2, val_every: 0,"
                             " log_every: 4, checkpoint_every: 0, eval_every: 4, eval_items: 4,"
                             " best_metric: val_gap_closed");
  auto r = test::run_command(test::motiongpt_bin() + " pipeline run " + cfg + " --to finetune 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;

  const auto rows = test::read_metrics_csv(work + "/finetune/metrics.csv");
  ASSERT_EQ(rows.size(), 12u);
  double best = -INFINITY;
  int64_t best_step = -1;
  for (const auto& row : rows) {
    const int64_t step = int64_t(row.at("step"));
    const double reproduced = row.at("val_reproduced"), gap = row.at("val_gap_closed");
    // No evaluator is configured: no R-Precision estimate, on any step.
    EXPECT_TRUE(std::isnan(row.at("val_r_precision_top3"))) << "step " << step;
    if (step % 4 != 0) {
      EXPECT_TRUE(std::isnan(reproduced) && std::isnan(gap)) << "step " << step;
      continue;
    }
    EXPECT_TRUE(reproduced >= 0 && reproduced <= 1) << "step " << step << ": " << reproduced;
    ASSERT_TRUE(std::isfinite(gap)) << "step " << step;
    if (gap > best) best = gap, best_step = step;
  }

  const Json state = Json::parse(read_file(work + "/finetune/checkpoints/step-000012/trainer_state.json"));
  EXPECT_EQ(int64_t(state.at("last").at("best_step").as_double()), best_step);
  EXPECT_NEAR(state.at("last").at("best_value").as_double(), best, 1e-6);  // the CSV keeps 9 digits
  EXPECT_TRUE(fs::exists(work + "/finetune/best_adapter/adapter_model.safetensors"));
  EXPECT_TRUE(fs::exists(work + "/finetune/best_adapter/adapter_config.json"));
  EXPECT_NE(r.output.find("finetune: best val_gap_closed"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace mg
