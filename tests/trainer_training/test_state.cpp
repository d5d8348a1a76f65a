// Trainer state, resume policy and metrics.csv: exact round trips, strict reads, the
// refusal that names the changed setting, the resume-time cut of metrics rows, and the
// curves drawn from the file (loss.png, opened by Pillow).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "checkpoints/store/checkpoint_store.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "tests/common/test_env.h"
#include "trainer/training/metrics_csv.h"
#include "trainer/training/resume.h"
#include "trainer/training/trainer_state.h"
#include "trainer/training/training_curves.h"

namespace mg {
namespace {

TrainerState sample_state() {
  TrainerState s;
  s.recipe = "finetune";
  s.step = 120;
  s.world_size = 2;
  s.epoch = 3;
  s.fingerprint = "finetune.lr: 0.003\nlora.rank: 64\n";
  s.elapsed_s = 12.5;
  s.items_seen = 987654321;
  s.last = {{"loss", 0.75}, {"val_loss", 0.5}};
  return s;
}

TEST(TrainerState, JsonRoundTrip) {
  const TrainerState a = sample_state();
  const TrainerState b = TrainerState::from_json(a.to_json(), "x.json");
  EXPECT_EQ(b.recipe, "finetune");
  EXPECT_EQ(b.step, 120);
  EXPECT_EQ(b.world_size, 2);
  EXPECT_EQ(b.epoch, 3);
  EXPECT_EQ(b.fingerprint, a.fingerprint);
  EXPECT_EQ(b.elapsed_s, 12.5);
  EXPECT_EQ(b.items_seen, 987654321);
  EXPECT_EQ(b.last, a.last);
  EXPECT_THROW(TrainerState::from_json("{\"format\": \"other\", \"version\": 1}", "x.json"), Error);
  std::string tampered = a.to_json();
  tampered.replace(tampered.find("0.003"), 5, "0.005");
  EXPECT_THROW(TrainerState::from_json(tampered, "x.json"), Error);  // sha256 no longer matches
}

TEST(TrainerState, StepSeedsDifferPerRankAndStep) {
  EXPECT_EQ(step_seed(1, 0, 5), step_seed(1, 0, 5));
  EXPECT_NE(step_seed(1, 0, 5), step_seed(1, 1, 5));
  EXPECT_NE(step_seed(1, 0, 5), step_seed(1, 0, 6));
  EXPECT_NE(step_seed(1, 0, 5), step_seed(2, 0, 5));
}

TEST(TrainerState, RefusalNamesTheChangedSetting) {
  EXPECT_EQ(first_difference("a: 1\nb: 2\n", "a: 1\nb: 2\n"), "");
  EXPECT_EQ(first_difference("a: 1\nb: 2\n", "a: 1\nb: 3\n"), "checkpoint has 'b: 2', this run has 'b: 3'");
  const TrainerState s = sample_state();
  EXPECT_NO_THROW(check_resumable(s, "finetune", s.fingerprint, false, "ck", "finetune.resume"));
  try {
    check_resumable(s, "finetune", "finetune.lr: 0.001\nlora.rank: 64\n", false, "ck", "finetune.resume");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'finetune.lr: 0.003', this run has 'finetune.lr: 0.001'"),
              std::string::npos) << e.what();
    EXPECT_EQ(e.field_name(), "finetune.resume");
  }
  EXPECT_NO_THROW(check_resumable(s, "finetune", "finetune.lr: 0.001\n", true, "ck", "f"));
  EXPECT_THROW(check_resumable(s, "vqvae-train", s.fingerprint, true, "ck", "f"), Error);  // never another recipe
}

TEST(ResumePolicy, AutoNeverAndDirectory) {
  test::TempDir tmp;
  CheckpointStore store(tmp / "checkpoints", 3);
  EXPECT_EQ(parse_resume_policy("auto", "f").kind, ResumePolicy::Kind::Auto);
  EXPECT_EQ(parse_resume_policy("never", "f").kind, ResumePolicy::Kind::Never);
  EXPECT_EQ(parse_resume_policy("/x/step-000010", "f").dir, "/x/step-000010");
  EXPECT_THROW(parse_resume_policy("", "f"), Error);
  EXPECT_FALSE(choose_checkpoint(parse_resume_policy("auto", "f"), store, "f"));
  EXPECT_FALSE(choose_checkpoint(parse_resume_policy("never", "f"), store, "f"));
  const std::string dir = store.save(10, [](const std::string& d) { write_file_atomically(d + "/x.txt", "x"); });
  EXPECT_EQ(choose_checkpoint(parse_resume_policy("auto", "f"), store, "f"), dir);
  EXPECT_EQ(choose_checkpoint(parse_resume_policy(dir, "f"), store, "f"), dir);
  EXPECT_THROW(choose_checkpoint(parse_resume_policy("never", "f"), store, "f"), Error);  // would mix runs
  EXPECT_THROW(choose_checkpoint(parse_resume_policy(tmp / "nope", "f"), store, "f"), Error);
}

TEST(MetricsCsv, ResumeCutsRowsAfterTheCheckpoint) {
  test::TempDir tmp;
  const std::string path = tmp / "metrics.csv";
  const std::vector<std::string> cols = {"step", "loss", "val_loss", "lr"};
  {
    MetricsCsv log(path, cols, -1);
    for (int s = 1; s <= 5; ++s) log.append({double(s), 1.0 / s, std::nullopt, 1e-3});
  }
  { std::ofstream(path, std::ios::app) << "6,0.1"; }  // a row torn by SIGKILL
  {
    MetricsCsv log(path, cols, 3);
    log.append({4.0, 0.75, 2.5, 1e-3});
    EXPECT_THROW(log.append({5.0}), Error);
  }
  const std::string text = read_file(path);
  EXPECT_EQ(text.rfind("step,loss,val_loss,lr\n", 0), 0u);
  EXPECT_EQ(text.find("\n5,"), std::string::npos) << text;
  EXPECT_EQ(text.find("6,0.1"), std::string::npos) << text;
  EXPECT_NE(text.find("\n3,0.333333333,,0.001\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\n4,0.75,2.5,0.001\n"), std::string::npos) << text;
  // Other columns (another recipe version): the file starts over rather than mixing.
  { MetricsCsv log(path, {"step", "loss"}, 4); }
  EXPECT_EQ(read_file(path), "step,loss\n");
}

TEST(MetricsCsv, ReadsBackWhatTheWriterWroteAndNamesABadCell) {
  test::TempDir tmp;
  const std::string path = tmp / "metrics.csv";
  {
    MetricsCsv log(path, {"step", "loss", "val_loss", "lr"}, -1);
    log.append({1.0, 2.5, std::nullopt, 1e-4});
    log.append({2.0, 2.25, 2.125, 2e-4});
  }
  { std::ofstream(path, std::ios::app) << "3,2.0"; }  // torn by SIGKILL: not a row
  const MetricsTable t = read_metrics_csv(path);
  EXPECT_EQ(t.columns, (std::vector<std::string>{"step", "loss", "val_loss", "lr"}));
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.column("loss"), (std::vector<double>{2.5, 2.25}));
  EXPECT_TRUE(std::isnan(t.column("val_loss")[0]));
  EXPECT_EQ(t.column("val_loss")[1], 2.125);
  EXPECT_TRUE(t.column("absent").empty());

  write_file_atomically(path, "step,loss\n1,0.5\n2,x1\n");
  try {
    read_metrics_csv(path);
    FAIL() << "a bad cell was read";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("loss"), std::string::npos) << m;
    EXPECT_NE(m.find("x1"), std::string::npos) << m;
  }
  write_file_atomically(path, "step,loss\n1,0.5,7\n");
  EXPECT_THROW(read_metrics_csv(path), Error);
  write_file_atomically(path, "loss,step\n");
  EXPECT_THROW(read_metrics_csv(path), Error);
}

TEST(TrainingCurves, OneChartPerQuantityWithValuesAndAPngPillowOpens) {
  test::TempDir tmp;
  const std::string path = tmp / "metrics.csv";
  {
    MetricsCsv log(path, {"step", "loss", "val_loss", "lr", "grad_norm", "val_reproduced"}, -1);
    for (int s = 1; s <= 40; ++s)
      log.append({double(s), 3.0 / s, s % 10 == 0 ? std::optional<double>(3.5 / s) : std::nullopt, 1e-3 * s / 40,
                  1.0 + 0.1 * (s % 3), std::nullopt});
  }
  const std::vector<Chart> charts = training_charts(read_metrics_csv(path));
  ASSERT_EQ(charts.size(), 3u);  // loss + val_loss, learning rate, gradient norm; no empty chart
  EXPECT_EQ(charts[0].title, "loss");
  ASSERT_EQ(charts[0].series.size(), 2u);
  EXPECT_EQ(charts[0].series[1].name, "val_loss");
  EXPECT_EQ(charts[0].series[1].y[9], 0.35);
  EXPECT_EQ(charts[1].title, "learning rate");
  EXPECT_EQ(charts[2].title, "gradient norm");
  write_training_curves_png(path, tmp / "loss.png");
  MG_REQUIRE_PYTHON("PIL");
  auto r = test::run_python("from PIL import Image\nim = Image.open('" + tmp / "loss.png" + "')\n"
                            "assert im.size == (640, 720), im.size\n"
                            "px = im.convert('RGB').getdata()\n"
                            "assert (40, 80, 215) in set(px) and (245, 150, 20) in set(px)\n");  // both series drawn
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

}  // namespace
}  // namespace mg
