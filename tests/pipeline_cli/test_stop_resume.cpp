// A clean stop inside `pipeline run`: SIGTERM during vqvae-train gives exit 75 (stopped,
// checkpoint saved), the stage records no stamp and the pipeline says how to resume;
// running the same command again resumes the stage from its checkpoint and finishes.
// The same for evaluate on 2 ranks: the resumed report is the uninterrupted one.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/atomic_file.h"
#include "tests/common/test_env.h"
#include "tests/pipeline_cli/cli_test_util.h"

namespace mg {
namespace {
namespace fs = std::filesystem;

TEST(PipelineStop, SigtermStopsThePipelineAndTheSameCommandResumes) {
  test::TempDir dir("pstop");
  const std::string work = dir / "run", cfg = dir / "stop.yaml";
  {
    std::ofstream f(cfg);
    f << "run: {name: t, work_dir: " << work << ", seed: 5, threads: 1}\n"
      << "data: {source: synthetic, synthetic: {clips_per_family: 6}}\n"
      << "vqvae:\n"
      << "  model: {nb_code: 32, code_dim: 16, width: 16, depth: 1}\n"
      << "  train: {steps: 4000, batch: 8, window: 32, warmup_steps: 10, milestones: [3000],"
      << " log_every: 20, val_every: 0, checkpoint_every: 500}\n";
  }
  const std::string run = test::motiongpt_bin() + " pipeline run " + cfg + " --to vqvae-train";
  const std::string metrics = work + "/vqvae/metrics.csv";
  auto r = test::run_command(run + " > " + (dir / "first.log") + " 2>&1 & pid=$!; "
                             "while [ $(cat " + metrics + " 2>/dev/null | wc -l) -lt 3 ]; do sleep 0.05; done; "
                             "kill -TERM $pid; wait $pid; echo rc=$?");
  const std::string first = test::run_command("cat " + (dir / "first.log")).output;
  ASSERT_NE(r.output.find("rc=75"), std::string::npos) << r.output << first;
  EXPECT_NE(first.find("Run the same `pipeline run` command again"), std::string::npos) << first;
  EXPECT_FALSE(fs::exists(work + "/.stamps/vqvae-train.json"));
  EXPECT_TRUE(fs::exists(work + "/.stamps/prepare.json"));
  EXPECT_TRUE(fs::exists(work + "/vqvae/checkpoints/LATEST"));

  r = test::run_command(run + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("prepare: up to date"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("resumed from"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(work + "/.stamps/vqvae-train.json"));
}

TEST(PipelineStop, SigtermStopsEvaluateOnTwoRanksAndTheSameCommandContinuesToTheSameReport) {
  test::TempDir dir("estop");
  const std::string work = dir / "run", cfg = dir / "eval.yaml";
  auto r = test::make_tiny_trained_run(cfg, work, "generate: {samples_per_task: 1, render: false, bvh: false}\n"
                                                  "evaluate: {ranks: 2, repeats: 40, tasks: [init, last, key]}\n");
  ASSERT_EQ(r.exit_code, 0) << r.output;

  const std::string eval = test::motiongpt_bin() + " evaluate " + cfg;
  ASSERT_EQ(test::run_command(eval + " --set evaluate.output=whole > " + (dir / "whole.log") + " 2>&1").exit_code, 0)
      << test::run_command("cat " + (dir / "whole.log")).output;
  const std::string part = work + "/evaluate/partial/repeat-002.json";
  r = test::run_command(eval + " > " + (dir / "first.log") + " 2>&1 & pid=$!; "
                        "while [ ! -e " + part + " ]; do sleep 0.02; done; kill -TERM $pid; wait $pid; echo rc=$?");
  const std::string first = test::run_command("cat " + (dir / "first.log")).output;
  ASSERT_NE(r.output.find("rc=75"), std::string::npos) << r.output << first;
  EXPECT_NE(first.find("stop requested"), std::string::npos) << first;
  EXPECT_FALSE(fs::exists(work + "/evaluate/report.json"));
  EXPECT_FALSE(fs::exists(work + "/evaluate/partial/repeat-039.json"));

  r = test::run_command(eval + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("answers of repeat-000 from"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(work + "/evaluate/report.json"), read_file(work + "/whole/report.json"));
  EXPECT_FALSE(fs::exists(work + "/evaluate/partial"));
}

}  // namespace
}  // namespace mg
