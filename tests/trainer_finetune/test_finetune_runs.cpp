// End-to-end runs of `motiongpt finetune` on a tiny model, directly and under
// `mpirun -np 2`: data-parallel equivalence, bit-exact resume after SIGKILL and after
// SIGTERM, a dead rank ending the job, a damaged checkpoint skipped, bad input refused
// on every rank before compute.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <filesystem>
#include <fstream>
#include <thread>

#include "checkpoints/store/checkpoint_store.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/sha256.h"
#include "tests/common/test_env.h"
#include "tests/trainer_finetune/tiny_run.h"

namespace mg {
namespace {

namespace fs = std::filesystem;
using test::CommandResult;

// Steps of 8 examples as 2 ranks x 2 micro-batches of 2 (or 1 x 4 x 2).
const char* kFinetune =
    "  global_batch: 8\n  micro_batch: 2\n  warmup_steps: 3\n  val_every: 5\n"
    "  val_examples: 8\n  log_every: 1\n";

class FinetuneRuns : public ::testing::Test {
 public:
  static void SetUpTestSuite() {
    tmp_ = new test::TempDir("finetune-runs");
    setup_ = new test::TinySetup(test::make_tiny_setup(tmp_->path()));
  }
  static void TearDownTestSuite() {
    delete setup_;
    delete tmp_;
  }
  // Writes a config for run `name` and returns its path; the run dir is dir(name).
  std::string config(const std::string& name, const std::string& extra, const std::string& lora = "") {
    const std::string path = tmp_->path() + "/" + name + ".yaml";
    test::write_tiny_config(path, *setup_, dir(name), std::string(kFinetune) + extra, lora);
    return path;
  }
  static std::string dir(const std::string& name) { return tmp_->path() + "/" + name; }
  static std::string ckpt(const std::string& name, int64_t step) {
    return dir(name) + "/checkpoints/" + CheckpointStore::dir_name(step);
  }
  CommandResult run(int np, const std::string& cfg, const std::vector<std::string>& extra = {}) {
    return test::run_command(test::shell_line(test::finetune_argv(np, cfg, extra)));
  }
  // The uninterrupted W-rank 30-step reference run (made once, shared by tests).
  std::string reference(int np) {
    const std::string name = "reference_np" + std::to_string(np);
    if (!fs::exists(dir(name) + "/adapter")) {
      CommandResult r = run(np, config(name, "  steps: 30\n  checkpoint_every: 10\n"));
      EXPECT_EQ(r.exit_code, 0) << r.output;
    }
    return name;
  }
  static test::TempDir* tmp_;
  static test::TinySetup* setup_;
};
test::TempDir* FinetuneRuns::tmp_ = nullptr;
test::TinySetup* FinetuneRuns::setup_ = nullptr;

bool wait_until(const std::function<bool()>& pred, double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return false;
}

// ||a - b|| / ||b|| over one tensor.
double relative_difference(const std::vector<float>& a, const std::vector<float>& b) {
  double d = 0, n = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    d += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
    n += double(b[i]) * b[i];
  }
  return std::sqrt(d) / std::max(std::sqrt(n), 1e-30);
}

void expect_same_final_state(const std::string& a, const std::string& b) {
  for (const char* file : {"adapter.safetensors", "optimizer.safetensors"})
    EXPECT_EQ(test::read_f32_tensors(a + "/" + file), test::read_f32_tensors(b + "/" + file)) << file;
}

TEST_F(FinetuneRuns, TwoRanksEqualOneRankWithTheSameGlobalBatch) {
  // Dropout off: ranks draw different dropout masks than one rank would.
  const std::string lora = "  dropout: 0.0\n";
  CommandResult two = run(2, config("equiv_np2", "  steps: 10\n", lora));
  ASSERT_EQ(two.exit_code, 0) << two.output;
  CommandResult one = run(1, config("equiv_np1", "  steps: 10\n", lora));
  ASSERT_EQ(one.exit_code, 0) << one.output;
  EXPECT_NE(two.output.find("2 ranks x 2 micro-batches"), std::string::npos) << two.output;
  EXPECT_NE(one.output.find("1 ranks x 4 micro-batches"), std::string::npos) << one.output;
  auto a = test::read_f32_tensors(ckpt("equiv_np2", 10) + "/adapter.safetensors");
  auto b = test::read_f32_tensors(ckpt("equiv_np1", 10) + "/adapter.safetensors");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 8u);  // 2 layers x (q, v) x (A, B)
  for (const auto& [name, values] : b) {
    EXPECT_LT(relative_difference(a.at(name), values), 1e-6) << name;
    if (name.find("lora_B") != std::string::npos) {  // B starts at zero: it must have trained
      EXPECT_GT(relative_difference(std::vector<float>(values.size(), 0.0f), values), 0.0) << name;
    }
  }
}

TEST_F(FinetuneRuns, ResumeAfterSigkillIsBitExact) {
  const std::string ref = reference(2);
  const std::string cfg = config("killed", "  steps: 30\n  checkpoint_every: 10\n");
  pid_t mpirun = test::spawn_logged(test::finetune_argv(2, cfg), dir("killed.log"));
  ASSERT_GT(mpirun, 0);
  const std::string metrics = dir("killed") + "/metrics.csv";
  ASSERT_TRUE(wait_until([&] { return test::last_metrics_step(metrics) >= 13; }, 120));
  for (pid_t rank : test::children_of(mpirun)) ::kill(rank, SIGKILL);
  EXPECT_NE(test::wait_for_exit(mpirun, 60), 0);
  // Killed between checkpoints: step 10 saved, rows past it in metrics.csv.
  EXPECT_EQ(CheckpointStore::step_of(CheckpointStore(dir("killed") + "/checkpoints", 3).latest_valid().value_or("")), 10);
  EXPECT_GT(test::last_metrics_step(metrics), 10);
  CommandResult resumed = run(2, cfg);
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resumed from"), std::string::npos) << resumed.output;
  expect_same_final_state(ckpt("killed", 30), ckpt(ref, 30));
  EXPECT_EQ(test::deterministic_metrics(metrics), test::deterministic_metrics(dir(ref) + "/metrics.csv"));
}

// SIGTERM to every rank, as Slurm does on preemption (np 1: the lone process): a
// checkpoint at the stop step and exit kExitStopped, through mpirun too.
void sigterm_then_resume(FinetuneRuns* t, int np, const std::string& name, const std::string& cfg,
                         const std::string& ref) {
  pid_t pid = test::spawn_logged(test::finetune_argv(np, cfg), t->dir(name + ".log"));
  ASSERT_GT(pid, 0);
  const std::string metrics = t->dir(name) + "/metrics.csv";
  ASSERT_TRUE(wait_until([&] { return test::last_metrics_step(metrics) >= 13; }, 120));
  if (np == 1) ::kill(pid, SIGTERM);
  for (pid_t rank : test::children_of(pid)) ::kill(rank, SIGTERM);
  ASSERT_EQ(test::wait_for_exit(pid, 60), kExitStopped) << test::run_command("cat " + t->dir(name + ".log")).output;
  const int64_t stopped = test::last_metrics_step(metrics);
  EXPECT_LT(stopped, 30);
  EXPECT_EQ(CheckpointStore::verify(t->ckpt(name, stopped)), "") << "no checkpoint at the stop step";
  CommandResult resumed = test::run_command(test::shell_line(test::finetune_argv(np, cfg)));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  expect_same_final_state(t->ckpt(name, 30), t->ckpt(ref, 30));
  EXPECT_EQ(test::deterministic_metrics(metrics), test::deterministic_metrics(t->dir(ref) + "/metrics.csv"));
}

TEST_F(FinetuneRuns, SigtermCheckpointsExitsStoppedAndResumesExactly) {
  sigterm_then_resume(this, 1, "term_np1", config("term_np1", "  steps: 30\n  checkpoint_every: 10\n"), reference(1));
  sigterm_then_resume(this, 2, "term_np2", config("term_np2", "  steps: 30\n  checkpoint_every: 10\n"), reference(2));
}

TEST_F(FinetuneRuns, DeadRankEndsTheJobAndADamagedCheckpointIsSkipped) {
  const std::string cfg = config("dead", "  steps: 100000\n  checkpoint_every: 5\n  keep_last: 5\n");
  pid_t mpirun = test::spawn_logged(test::finetune_argv(2, cfg), dir("dead.log"));
  ASSERT_GT(mpirun, 0);
  ASSERT_TRUE(wait_until([&] { return test::last_metrics_step(dir("dead") + "/metrics.csv") >= 11; }, 120));
  pid_t victim = 0;
  for (pid_t p : test::children_of(mpirun))
    if (test::mpi_rank_of(p) == 1) victim = p;
  ASSERT_GT(victim, 0);
  const auto t0 = std::chrono::steady_clock::now();
  ::kill(victim, SIGKILL);
  const int code = test::wait_for_exit(mpirun, 60);
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(code, -1) << "the job hung after a rank died";
  EXPECT_NE(code, 0);
  EXPECT_LT(took, 60.0);
  CheckpointStore store(dir("dead") + "/checkpoints", 5);
  std::vector<std::string> saved = store.list();
  ASSERT_GE(saved.size(), 2u);
  for (const auto& d : saved) EXPECT_EQ(CheckpointStore::verify(d), "") << d;
  // Damage the newest: resume must fall back to the one before it.
  const std::string newest = saved.back(), previous = saved[saved.size() - 2];
  { std::fstream f(newest + "/adapter.safetensors", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(-4, std::ios::end);
    f.write("\x7f\x7f\x7f\x7f", 4); }
  EXPECT_NE(CheckpointStore::verify(newest), "");
  const int64_t resume_step = CheckpointStore::step_of(previous);
  CommandResult r = run(2, cfg, {"--set", "finetune.steps=" + std::to_string(resume_step + 2)});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(fs::path(newest).filename().string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("resumed from " + previous), std::string::npos) << r.output;
}

TEST_F(FinetuneRuns, LaunchesItselfUnderMpirunWhenRanksIsSet) {
  // Not started by mpirun, finetune.ranks 2: the stage re-executes itself under mpirun.
  CommandResult r = run(1, config("self_launch", "  steps: 2\n  ranks: 2\n"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("launching 2 ranks"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("2 ranks x 2 micro-batches"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(dir("self_launch") + "/adapter/adapter_model.safetensors"));
  EXPECT_EQ(test::last_metrics_step(dir("self_launch") + "/metrics.csv"), 2);
  // The launching process and rank 0 write the stage's log file; rank 1 only stderr.
  const std::string log = read_file(tmp_->path() + "/logs/finetune.log");
  EXPECT_NE(log.find("launching 2 ranks"), std::string::npos) << log;
  EXPECT_NE(log.find("[r0] "), std::string::npos) << log;
  EXPECT_EQ(log.find("[r1] "), std::string::npos) << log;
}

// Bad input: exit 2, the message from both ranks, nothing written to the run dir.
void expect_refused(FinetuneRuns* t, const CommandResult& r, const std::string& name, const std::string& words) {
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(test::count_of(r.output, words), 2u) << "expected the error from both ranks:\n" << r.output;
  EXPECT_FALSE(fs::exists(t->dir(name) + "/metrics.csv"));
  EXPECT_FALSE(fs::exists(t->dir(name) + "/checkpoints"));
}

TEST_F(FinetuneRuns, BadInputIsRefusedOnEveryRankBeforeCompute) {
  const std::string other_data = tmp_->path() + "/other_tokenizer.h5";
  test::write_tiny_instructions(other_data, sha256_hex("another tokenizer"), {}, 3);
  CommandResult r = run(2, config("bad_tok", "  steps: 2\n"), {"--set", "finetune.instructions=" + other_data});
  expect_refused(this, r, "bad_tok", "different tokenizer than the base model");

  // Answer noise needs the code tokens of a real SentencePiece model; the tiny setup's is not one.
  r = run(2, config("bad_noise", "  steps: 2\n  answer_noise: 0.3\n"));
  expect_refused(this, r, "bad_noise", "tokenizer.model: not a SentencePiece model");

  r = run(2, config("bad_batch", "  steps: 2\n"), {"--set", "finetune.global_batch=6"});
  expect_refused(this, r, "bad_batch", "is not a multiple of micro_batch x ranks = 2 x 2");

  test::TinyShape empty;
  empty.train_examples = 0;
  const std::string empty_data = tmp_->path() + "/empty_train.h5";
  test::write_tiny_instructions(empty_data, sha256_file(setup_->model_dir + "/tokenizer.model"), empty, 3);
  r = run(2, config("bad_empty", "  steps: 2\n"), {"--set", "finetune.instructions=" + empty_data});
  expect_refused(this, r, "bad_empty", "is empty");

  const std::string broken_model = tmp_->path() + "/model_without_weights";
  fs::create_directories(broken_model);
  for (const char* f : {"config.json", "tokenizer.model"}) fs::copy_file(setup_->model_dir + "/" + f, broken_model + "/" + f);
  r = run(2, config("bad_model", "  steps: 2\n"), {"--set", "model.dir=" + broken_model});
  expect_refused(this, r, "bad_model", broken_model);
}

}  // namespace
}  // namespace mg
