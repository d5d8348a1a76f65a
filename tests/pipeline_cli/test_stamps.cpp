// Stage stamps as `pipeline run` uses them, end to end on a tiny synthetic dataset and
// VQ-VAE: an output damaged after its stage ran makes that stage run again; an option
// that cannot change a result (vqvae.train.log_every) leaves every stage up to date
// (tests/pipeline_config/test_runner.cpp has the options that do change one); a run
// with nothing to do reads no input (the hash cache of the work dir).
#include <gtest/gtest.h>

#include <filesystem>

#include "core/atomic_file.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {

namespace fs = std::filesystem;

#define EXPECT_CONTAINS(hay, needle) EXPECT_NE(std::string(hay).find(needle), std::string::npos) << (hay)

class Stamps : public ::testing::Test {
 protected:
  void SetUp() override {
    write_file_atomically(cfg_, "run:\n  work_dir: " + work_ +
                                    "\n  seed: 11\ndata:\n  source: synthetic\n  synthetic:\n"
                                    "    clips_per_family: 6\n"
                                    "vqvae:\n  model:\n    nb_code: 16\n    code_dim: 16\n    width: 16\n"
                                    "    depth: 1\n  train:\n    steps: 2\n    batch: 4\n    window: 16\n"
                                    "    log_every: 1\n    val_every: 0\n");
  }
  test::CommandResult run(const std::string& args) {
    return test::run_command(test::motiongpt_bin() + " pipeline run " + cfg_ + " " + args);
  }
  test::TempDir dir_;
  const std::string work_ = dir_ / "work", cfg_ = dir_ / "tiny.yaml";
};

TEST_F(Stamps, AnOutputDamagedAfterItsStageRanMakesThatStageRunAgain) {
  auto first = run("--to prepare");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::string motions = work_ + "/motions.h5";
  fs::resize_file(motions, fs::file_size(motions) / 2);  // truncated (a full disk, a bad copy)
  auto second = run("--to vqvae-train");
  EXPECT_EQ(second.exit_code, 0) << second.output;
  EXPECT_CONTAINS(second.output, "prepare: running");
  EXPECT_CONTAINS(second.output, "vqvae-train: running");
  // Replaced by an older copy of the same size and mtime (another inode): run again too.
  const std::string copy = dir_ / "copy.h5";
  fs::copy_file(motions, copy);
  fs::last_write_time(copy, fs::last_write_time(motions));
  fs::rename(copy, motions);
  auto third = run("--to prepare");
  EXPECT_EQ(third.exit_code, 0) << third.output;
  EXPECT_CONTAINS(third.output, "prepare: running");
}

TEST_F(Stamps, ResultFreeOptionsLeaveStagesUpToDateAndANoOpRunReadsNoInput) {
  auto first = run("--to tokenize");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  auto logging = run("--to tokenize --set vqvae.train.log_every=7 --set vqvae.train.checkpoint_every=5");
  EXPECT_EQ(logging.exit_code, 0) << logging.output;
  EXPECT_CONTAINS(logging.output, "vqvae-train: up to date");
  EXPECT_CONTAINS(logging.output, "tokenize: up to date");
  EXPECT_CONTAINS(logging.output, "everything is up to date");
  auto noop = run("--to tokenize --set run.log_level=debug");
  EXPECT_EQ(noop.exit_code, 0) << noop.output;
  EXPECT_CONTAINS(noop.output, "everything is up to date");
  EXPECT_CONTAINS(noop.output, "pipeline: 0 input files read and hashed");
}

}  // namespace
}  // namespace mg
