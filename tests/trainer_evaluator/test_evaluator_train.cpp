#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"
#include "tests/common/test_env.h"
#include "tests/trainer_finetune/tiny_run.h"
#include "trainer/evaluator/evaluator_trainer.h"
#include "trainer/evaluator/text_motion_evaluator.h"

namespace mg {
namespace {
namespace fs = std::filesystem;

// 40 clips per family: 4 val and 4 test motions per family, 40 each (one pool of 32).
// Unframed clips (framing 0): the text tells the whole motion, so a small evaluator
// learns retrieval in a few hundred steps.
std::string write_config(const test::TempDir& dir, const std::string& name, int steps = 200,
                         int movement_steps = 40, const std::string& extra = "") {
  const std::string path = dir / (name + ".yaml");
  std::ofstream f(path);
  f << "run: {name: t, work_dir: " << (dir / name) << ", seed: 3, threads: 1}\n"
    << "data: {source: synthetic, synthetic: {clips_per_family: 40, val_fraction: 0.1, framing: 0}}\n"
    << "evaluator_train:\n  enabled: true\n  word_dim: 16\n  text_hidden: 32\n  movement_hidden: 32\n"
    << "  movement_latent: 32\n  motion_hidden: 32\n  embedding: 32\n  movement_steps: " << movement_steps
    << "\n  movement_batch: 16\n  steps: " << steps
    << "\n  global_batch: 32\n  micro_batch: 16\n  lr: 0.002\n  movement_lr: 0.002\n  val_every: 100\n"
    << "  log_every: 10\n  checkpoint_every: 60\n" << extra;
  return path;
}

std::string cli(const std::string& args) { return test::motiongpt_bin() + " " + args + " 2>&1"; }

class EvaluatorTrain : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("evtrain");
    // One prepared dataset, copied into every run's work dir.
    const std::string cfg = write_config(*dir_, "data");
    auto r = test::run_command(cli("prepare " + cfg));
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  static void TearDownTestSuite() { delete dir_; }
  static std::string work(const std::string& name) {
    const std::string w = *dir_ / name;
    fs::create_directories(w);
    if (!fs::exists(w + "/motions.h5")) fs::copy_file(*dir_ / "data/motions.h5", w + "/motions.h5");
    return w;
  }
  static test::TempDir* dir_;
};
test::TempDir* EvaluatorTrain::dir_ = nullptr;

TEST_F(EvaluatorTrain, LearnsToRetrieveAndWritesWhatEvaluateReads) {
  MG_REQUIRE_PYTHON("numpy");
  const std::string w = work("full"), cfg = write_config(*dir_, "full", 400);
  auto r = test::run_command(cli("evaluator-train " + cfg));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Json report = Json::parse(read_file(w + "/evaluator/report.json"), "report.json");
  const double top3 = report.at("real_motions").at("test").at("r_precision_top3").as_double();
  EXPECT_GT(top3, 0.3) << "chance is 3/32";
  EXPECT_EQ(report.at("real_motions").at("test").at("items").as_int(), 32);
  // The folder loads the way evaluate loads it, and numpy agrees with the word list.
  const TextMotionEvaluator ev(evaluator_files(w + "/evaluator"), 263, torch::kCPU);
  auto py = test::run_python("import numpy as np\nv = np.load('" + w + "/evaluator/word_vectors.npy')\n"
                             "words = open('" + w + "/evaluator/words.txt').read().split('\\n')[:-1]\n"
                             "assert v.shape == (len(words), 16), (v.shape, len(words))\n"
                             "assert {'sos', 'eos', 'unk', 'walks'} <= set(words)\n"
                             "m = np.load('" + w + "/evaluator/mean.npy'); assert m.shape == (263,)\n");
  EXPECT_EQ(py.exit_code, 0) << py.output;
  // Installing the same files with evaluator-import gives the same folder.
  const std::string e = w + "/evaluator/";
  r = test::run_command(cli("evaluator-import " + cfg + " --weights " + e + "evaluator.safetensors --mean " + e +
                            "mean.npy --std " + e + "std.npy --glove-vectors " + e + "word_vectors.npy --glove-words " +
                            e + "words.txt --output " + w + "/imported"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"evaluator.safetensors", "mean.npy", "std.npy", "word_vectors.npy", "words.txt"})
    EXPECT_EQ(read_file(e + f), read_file(w + "/imported/" + f)) << f;
  // Word vectors of another width than the text encoder takes are refused, nothing written.
  r = test::run_command(cli("evaluator-import " + cfg + " --weights " + e + "evaluator.safetensors --mean " + e +
                            "mean.npy --std " + e + "std.npy --glove-vectors " + e + "mean.npy --glove-words " + e +
                            "words.txt --output " + w + "/bad"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(w + "/bad"));
}

TEST_F(EvaluatorTrain, SigtermThenResumeEqualsAnUninterruptedRunAndTwoRanksEqualOne) {
  const std::string a = work("ref"), b = work("term"), c1 = work("np1"), c2 = work("np2");
  const std::string ca = write_config(*dir_, "ref"), cb = write_config(*dir_, "term");
  // The movement phase's dropout masks are drawn per rank, so W ranks equal one rank in
  // the matching phase (no dropout) only: compare that phase alone.
  const std::string c1c = write_config(*dir_, "np1", 200, 0),
                    c2c = write_config(*dir_, "np2", 200, 0, "  ranks: 2\n");
  auto r = test::run_command(cli("evaluator-train " + ca));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = test::run_command(cli("evaluator-train " + cb) + " > " + (*dir_ / "term.log") + " & pid=$!; "
                        "while [ $(cat " + b + "/evaluator/metrics.csv 2>/dev/null | wc -l) -lt 10 ]; do sleep 0.05; done; "
                        "kill -TERM $pid; wait $pid; echo rc=$?");
  ASSERT_NE(r.output.find("rc=75"), std::string::npos) << r.output << read_file(*dir_ / "term.log");
  EXPECT_FALSE(fs::exists(b + "/evaluator/evaluator.safetensors"));
  r = test::run_command(cli("evaluator-train " + cb));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("resumed from"), std::string::npos) << r.output;
  const auto ref = test::read_f32_tensors(a + "/evaluator/evaluator.safetensors");
  EXPECT_EQ(ref, test::read_f32_tensors(b + "/evaluator/evaluator.safetensors"));  // bit for bit
  EXPECT_EQ(read_file(a + "/evaluator/report.json"), read_file(b + "/evaluator/report.json"));

  // Two ranks, each taking every other contrastive group: the same sums of the same
  // per-group gradients, to float rounding.
  r = test::run_command(cli("evaluator-train " + c1c));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = test::run_command("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " + cli("evaluator-train " + c2c));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto one = test::read_f32_tensors(c1 + "/evaluator/evaluator.safetensors");
  const auto two = test::read_f32_tensors(c2 + "/evaluator/evaluator.safetensors");
  ASSERT_EQ(two.size(), one.size());
  double worst = 0;
  for (const auto& [name, v] : one) {
    const auto& u = two.at(name);
    ASSERT_EQ(u.size(), v.size()) << name;
    for (size_t i = 0; i < v.size(); ++i) worst = std::max(worst, double(std::fabs(u[i] - v[i])) / (1e-3 + std::fabs(v[i])));
  }
  EXPECT_LT(worst, 1e-2);
}

}  // namespace
}  // namespace mg
