// CLI runs: prepare (synthetic) -> vqvae-train -> tokenize -> decode; SIGKILL + resume;
// bad input through the commands. No torch in this file: it drives the built binary.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "checkpoints/safetensors/safetensors.h"
#include "dataprep/h5/codes_file.h"
#include "dataprep/h5/motions_file.h"
#include "dataprep/motion/recovery.h"
#include "dataprep/npy/npy.h"
#include "tests/common/metrics_csv.h"
#include "tests/common/test_env.h"

namespace mg {
namespace {
namespace fs = std::filesystem;

// A demo-size run on the synthetic dataset (prepare's generator, 10 clips per family:
// 8 train, 1 val, 1 test each).
std::string write_config(const test::TempDir& dir, const std::string& work, int steps) {
  const std::string path = dir / (fs::path(work).filename().string() + ".yaml");
  std::ofstream f(path);
  f << "run: {name: t, work_dir: " << work << ", seed: 5, threads: 1}\n"
    << "data: {source: synthetic, synthetic: {clips_per_family: 10}}\n"
    << "vqvae:\n"
    << "  model: {nb_code: 64, code_dim: 32, width: 32, depth: 2}\n"
    << "  train: {steps: " << steps << ", batch: 16, window: 32, lr: 0.001, warmup_steps: 50,"
    << " milestones: [" << steps * 4 / 5 << "], log_every: 50, val_every: 250,"
    << " checkpoint_every: 100}\n";
  return path;
}

std::string cli(const std::string& args) { return test::motiongpt_bin() + " " + args + " 2>&1"; }

// Prepares the data in `a`, gives `b` the same motions.h5 and trains `a` without
// interruption: the reference an interrupted run in `b` must end equal to.
void train_reference_run(const test::TempDir& dir, const std::string& a, const std::string& b) {
  const std::string ca = write_config(dir, a, 600);
  fs::create_directories(a);
  auto r = test::run_command(cli("prepare --config " + ca));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  fs::create_directories(b);
  fs::copy_file(a + "/motions.h5", b + "/motions.h5");
  r = test::run_command(cli("vqvae-train --config " + ca));
  ASSERT_EQ(r.exit_code, 0) << r.output;
}

// The last validation MPJPE in a vqvae metrics.csv (-1 when none was logged).
double last_val_mpjpe(const std::string& metrics) {
  double v = -1;
  for (const auto& row : test::read_metrics_csv(metrics))
    if (std::isfinite(row.at("val_mpjpe_m"))) v = row.at("val_mpjpe_m");
  return v;
}

// MPJPE of predicting the mean pose (every frame = /mean) on the val clips, floored to
// whole codes as validation does.
double mean_pose_val_mpjpe(const std::string& motions) {
  MotionsFile m = read_motions(motions);
  double sum = 0;
  int64_t frames = 0;
  for (int32_t c : m.splits.at("val")) {
    const int64_t rows = m.rows(c) / 4 * 4;
    std::vector<float> pred;
    for (int64_t r = 0; r < rows; ++r) pred.insert(pred.end(), m.mean.begin(), m.mean.end());
    const auto a = recover_from_ric(pred.data(), rows, m.feature_dim);
    const auto b = recover_from_ric(m.clip_features(c), rows, m.feature_dim);
    double s = 0;
    for (size_t i = 0; i < a.size(); i += 3)
      s += std::sqrt((a[i] - b[i]) * (a[i] - b[i]) + (a[i + 1] - b[i + 1]) * (a[i + 1] - b[i + 1]) +
                     (a[i + 2] - b[i + 2]) * (a[i + 2] - b[i + 2]));
    sum += s / double(a.size() / 3) * double(rows);
    frames += rows;
  }
  return frames ? sum / double(frames) : 0.0;
}

std::vector<std::string> tensor_bytes(const std::string& path) {
  auto f = SafetensorsFile::open(path);
  std::vector<std::string> out;
  for (const auto& t : f->tensors()) out.push_back(t.name + std::string((const char*)t.data, t.nbytes));
  std::sort(out.begin(), out.end());
  return out;
}

// Threshold: 0.75 x the MPJPE of predicting the mean pose on the val clips, as in the
// unit test on the real clips (MPJPE is on global joints, so root-channel errors become
// trajectory drift; beating the mean pose needs codes that carry trajectory and pose).
TEST(VqvaeCli, PrepareTrainTokenizeDecodeOnSynthetic) {
  test::TempDir dir("vqcli");
  const std::string work = dir / "run", cfg = write_config(dir, work, 1500);
  fs::create_directories(work);
  auto r = test::run_command(cli("prepare --config " + cfg));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = test::run_command(cli("vqvae-train --config " + cfg));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double mpjpe = last_val_mpjpe(work + "/vqvae/metrics.csv");
  RecordProperty("val_mpjpe_m", std::to_string(mpjpe));
  EXPECT_GT(mpjpe, 0);
  const double baseline = mean_pose_val_mpjpe(work + "/motions.h5");
  RecordProperty("mean_pose_mpjpe_m", std::to_string(baseline));
  EXPECT_LT(mpjpe, 0.75 * baseline) << "mean pose " << baseline << "\n" << r.output;
  EXPECT_NE(r.output.find("codebook usage"), std::string::npos);
  r = test::run_command(cli("tokenize --config " + cfg));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  CodesFile codes = read_codes(work + "/codes.h5");
  ASSERT_GT(codes.sequences(), 30);
  EXPECT_EQ(codes.codebook_size, 64);
  EXPECT_EQ(codes.vqvae_sha256.size(), 64u);
  r = test::run_command(cli("decode --config " + cfg + " --codes-file " + work + "/codes.h5 --id " +
                            codes.ids[0] + " --output " + (dir / "dec")));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<int64_t> fshape, jshape;
  read_npy_f32(dir / "dec_features.npy", &fshape);
  read_npy_f32(dir / "dec_joints.npy", &jshape);
  EXPECT_EQ(fshape, (std::vector<int64_t>{4 * codes.length(0), 263}));
  EXPECT_EQ(jshape, (std::vector<int64_t>{4 * codes.length(0), 22, 3}));
  // An out-of-range code is bad input and writes nothing.
  r = test::run_command(cli("decode --config " + cfg + " --codes 1,2,64 --output " + (dir / "bad")));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("outside"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "bad_features.npy"));
}

TEST(VqvaeCli, SigkillThenResumeEqualsUninterruptedRun) {
  test::TempDir dir("vqkill");
  const std::string a = dir / "a", b = dir / "b";
  const std::string cb = write_config(dir, b, 600);
  ASSERT_NO_FATAL_FAILURE(train_reference_run(dir, a, b));
  test::CommandResult r;
  // Kill -9 as soon as the first checkpoint is complete (LATEST written).
  const std::string script = cli("vqvae-train --config " + cb) + " >/dev/null & pid=$!; "
      "while [ ! -f " + b + "/vqvae/checkpoints/LATEST ] && kill -0 $pid 2>/dev/null; do sleep 0.02; done; "
      "kill -9 $pid; wait $pid; echo rc=$?";
  r = test::run_command(script);
  EXPECT_NE(r.output.find("rc=137"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(b + "/vqvae/vqvae.safetensors"));
  r = test::run_command(cli("vqvae-train --config " + cb + " --resume auto"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("resumed from"), std::string::npos) << r.output;
  EXPECT_EQ(tensor_bytes(a + "/vqvae/vqvae.safetensors"), tensor_bytes(b + "/vqvae/vqvae.safetensors"));
}

// SIGTERM (Slurm's preemption): the step ends, a checkpoint is saved, exit 75; the same
// command resumes and ends bit-identical to an uninterrupted run. Then the resume rules:
// a logging-only change is no reason to refuse, a changed setting is refused by name,
// and a run resumed at its end reports the real last values, not zeros.
TEST(VqvaeCli, SigtermStopsWithACheckpointAndResumesExactly) {
  test::TempDir dir("vqterm");
  const std::string a = dir / "a", b = dir / "b";
  const std::string cb = write_config(dir, b, 600);
  ASSERT_NO_FATAL_FAILURE(train_reference_run(dir, a, b));
  test::CommandResult r;
  const std::string script = cli("vqvae-train --config " + cb) + " >" + (dir / "term.log") + " & pid=$!; "
      "while ! grep -q 'step,' " + b + "/vqvae/metrics.csv 2>/dev/null || [ $(wc -l < " + b +
      "/vqvae/metrics.csv) -lt 3 ]; do sleep 0.02; done; kill -TERM $pid; wait $pid; echo rc=$?";
  r = test::run_command(script);
  ASSERT_NE(r.output.find("rc=75"), std::string::npos) << r.output << test::run_command("cat " + (dir / "term.log")).output;
  EXPECT_FALSE(fs::exists(b + "/vqvae/vqvae.safetensors"));
  EXPECT_TRUE(fs::exists(b + "/vqvae/checkpoints/LATEST"));
  r = test::run_command(cli("vqvae-train --config " + cb + " --set vqvae.train.log_every=25"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("resumed from"), std::string::npos) << r.output;
  EXPECT_EQ(tensor_bytes(a + "/vqvae/vqvae.safetensors"), tensor_bytes(b + "/vqvae/vqvae.safetensors"));

  r = test::run_command(cli("vqvae-train --config " + cb + " --set vqvae.train.lr=0.002"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("'vqvae.train.lr: 0.001', this run has 'vqvae.train.lr: 0.002'"), std::string::npos)
      << r.output;

  r = test::run_command(cli("vqvae-train --config " + cb));  // resumed at the end: nothing to train
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double mpjpe = last_val_mpjpe(b + "/vqvae/metrics.csv");
  ASSERT_GT(mpjpe, 0);
  char want[64];
  std::snprintf(want, sizeof want, "val MPJPE %.4f m", mpjpe);
  EXPECT_NE(r.output.find(want), std::string::npos) << r.output;
}

TEST(VqvaeCli, ImportRejectsCorruptFileAndWritesNothing) {
  test::TempDir dir("vqimp");
  const std::string cfg = write_config(dir, dir / "run", 10);
  {
    std::ofstream f(dir / "corrupt.safetensors", std::ios::binary);
    const char len[8] = {char(0xff), char(0xff), char(0xff), char(0xff), 0, 0, 0, 0};
    f.write(len, 8);
    f << "{\"vqvae.x\":";
  }
  auto r = test::run_command(cli("vqvae-import --config " + cfg + " --weights " + (dir / "corrupt.safetensors")));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("corrupt.safetensors"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "run/vqvae/vqvae.safetensors"));
  r = test::run_command(cli("vqvae-import --config " + cfg));
  EXPECT_EQ(r.exit_code, 2) << r.output;
}

}  // namespace
}  // namespace mg
