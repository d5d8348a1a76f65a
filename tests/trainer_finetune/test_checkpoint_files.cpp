// Checkpoint files, trainer state and metrics.csv: exact round trips, strict reads, and
// the resume-time cut of metrics rows written after the last checkpoint.
#include <gtest/gtest.h>

#include <fstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "tests/common/test_env.h"
#include "trainer/finetune/checkpoint_io.h"
#include "trainer/finetune/metrics_log.h"
#include "trainer/finetune/trainer_state.h"

namespace mg {
namespace {

TrainerState sample_state() {
  TrainerState s;
  s.step = 120;
  s.world_size = 2;
  s.global_batch = 256;
  s.micro_batch = 4;
  s.seed = 1234;
  s.epoch = 3;
  s.config = "lr: 0.003\nrank: 64\n";
  s.config_sha256 = "ab";
  s.elapsed_s = 12.5;
  s.tokens_seen = 987654321;
  return s;
}

TEST(TrainerState, JsonRoundTrip) {
  TrainerState a = sample_state();
  TrainerState b = TrainerState::from_json(a.to_json(), "x.json");
  EXPECT_EQ(b.step, 120);
  EXPECT_EQ(b.world_size, 2);
  EXPECT_EQ(b.global_batch, 256);
  EXPECT_EQ(b.micro_batch, 4);
  EXPECT_EQ(b.seed, 1234);
  EXPECT_EQ(b.epoch, 3);
  EXPECT_EQ(b.config, a.config);
  EXPECT_EQ(b.elapsed_s, 12.5);
  EXPECT_EQ(b.tokens_seen, 987654321);
  EXPECT_THROW(TrainerState::from_json("{\"format\": \"other\", \"version\": 1}", "x.json"), Error);
}

TEST(TrainerState, StepSeedsDifferPerRankAndStep) {
  EXPECT_EQ(step_seed(1, 0, 5), step_seed(1, 0, 5));
  EXPECT_NE(step_seed(1, 0, 5), step_seed(1, 1, 5));
  EXPECT_NE(step_seed(1, 0, 5), step_seed(1, 0, 6));
  EXPECT_NE(step_seed(1, 0, 5), step_seed(2, 0, 5));
}

TEST(TrainerState, FirstDifferenceNamesTheLine) {
  EXPECT_EQ(first_difference("a: 1\nb: 2\n", "a: 1\nb: 2\n"), "");
  EXPECT_EQ(first_difference("a: 1\nb: 2\n", "a: 1\nb: 3\n"),
            "checkpoint has 'b: 2', the config has 'b: 3'");
}

std::vector<FlatParam> layout() {
  return {{"x.lora_A.weight", {2, 3}, 0, 6}, {"x.lora_B.weight", {4, 2}, 6, 8}};
}

TEST(CheckpointFiles, RoundTripIsExact) {
  test::TempDir tmp;
  std::vector<float> params(14), grads(14);
  for (size_t i = 0; i < 14; ++i) {
    params[i] = 0.1f * float(i) - 0.3f;
    grads[i] = 0.01f * float(i * i) - 0.05f;
  }
  AdamW adam(14, {});
  adam.step(params.data(), grads.data(), 1e-2);
  adam.step(params.data(), grads.data(), 2e-2);
  write_checkpoint_files(tmp.path(), layout(), params.data(), adam, sample_state());
  CheckpointContents c = read_checkpoint_files(tmp.path(), layout());
  EXPECT_EQ(c.params, params);
  EXPECT_EQ(c.exp_avg, adam.exp_avg());
  EXPECT_EQ(c.exp_avg_sq, adam.exp_avg_sq());
  EXPECT_EQ(c.adam_steps, 2);
  EXPECT_EQ(c.state.step, 120);
  // A different adapter layout (another LoRA rank) is refused, naming the tensor.
  std::vector<FlatParam> other = {{"x.lora_A.weight", {3, 3}, 0, 9}, {"x.lora_B.weight", {4, 3}, 9, 12}};
  try {
    read_checkpoint_files(tmp.path(), other);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.field_name(), "x.lora_A.weight");
    EXPECT_EQ(e.exit_code(), 2);
  }
}

std::string slurp(const std::string& p) { return read_file(p); }

TEST(MetricsLog, ResumeCutsRowsAfterTheCheckpoint) {
  test::TempDir tmp;
  const std::string path = tmp / "metrics.csv";
  {
    MetricsLog log(path, -1);
    for (int s = 1; s <= 5; ++s) log.append({s, 1.0 / s, 1e-3, 0.5, std::nullopt, 100, double(s), 0.1, 0.01});
  }
  { std::ofstream(path, std::ios::app) << "6,0.1"; }  // a row torn by SIGKILL
  {
    MetricsLog log(path, 3);
    log.append({4, 0.75, 1e-3, 0.5, 2.5, 100, 4, 0.1, 0.01});
  }
  const std::string text = slurp(path);
  EXPECT_EQ(text.find("\n5,"), std::string::npos) << text;
  EXPECT_EQ(text.find("6,0.1"), std::string::npos) << text;
  EXPECT_NE(text.find("\n3,0.333333333,,0.001,0.5,"), std::string::npos) << text;
  EXPECT_NE(text.find("\n4,0.75,2.5,0.001,0.5,"), std::string::npos) << text;
  EXPECT_EQ(text.rfind(MetricsLog::header(), 0), 0u);
}

}  // namespace
}  // namespace mg
