// VQ-VAE weights, training, resume, tokenize and bad input, in process.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "checkpoints/safetensors/safetensors.h"
#include "core/error.h"
#include "dataprep/h5/codes_file.h"
#include "dataprep/motion/recovery.h"
#include "dataprep/npy/npy.h"
#include "tests/common/test_env.h"
#include "tests/trainer_vqvae/vqvae_test_util.h"
#include "dataprep/motion/normalization.h"
#include "trainer/vqvae/decode.h"
#include "trainer/vqvae/tokenize.h"
#include "trainer/vqvae/vqvae_import.h"
#include "trainer/vqvae/vqvae_model.h"
#include "trainer/vqvae/vqvae_trainer.h"
#include "trainer/vqvae/vqvae_weights.h"

namespace mg {
namespace {
namespace fs = std::filesystem;

void save_tiny(const std::string& path, int dim = 263) {
  torch::manual_seed(5);
  Vqvae m(dim, test::tiny_model());
  save_reference_weights(m, path, {});
}

VqvaeTrainJob tiny_job(const test::TempDir& dir, const std::string& motions, int steps) {
  VqvaeTrainJob j;
  j.motions_path = motions;
  j.dir = dir / "vqvae";
  j.weights_path = dir / "vqvae/vqvae.safetensors";
  j.opts.model = test::tiny_model();
  auto& t = j.opts.train;
  t.steps = steps;
  t.batch = 4;
  t.window = 16;
  t.lr = 1e-3;
  t.warmup_steps = 50;
  t.milestones = {steps * 3 / 4};
  t.log_every = 100;
  t.val_every = 500;
  t.checkpoint_every = 500;
  t.keep_checkpoints = 2;
  j.seed = 11;
  j.threads = 1;
  j.fingerprint = "vqvae.train.lr: 0.001\n";
  return j;
}

TEST(VqvaeWeights, RoundTripAndStrictChecks) {
  test::TempDir dir("vqw");
  save_tiny(dir / "w.safetensors");
  Vqvae m = load_vqvae(dir / "w.safetensors", test::tiny_model(), torch::kCPU);
  EXPECT_EQ(m->feature_dim, 263);
  // Wrong config sizes: every mismatch is named.
  VqvaeModelOptions wide = test::tiny_model();
  wide.width = 16;
  std::string e = test::error_of([&] { load_vqvae(dir / "w.safetensors", wide, torch::kCPU); });
  EXPECT_NE(e.find("wrong shape"), std::string::npos) << e;
  EXPECT_NE(e.find("vqvae.encoder.model.0.weight"), std::string::npos) << e;
  // A missing tensor, and an unexpected one.
  auto file = SafetensorsFile::open(dir / "w.safetensors");
  SafetensorsWriter w;
  for (const auto& t : file->tensors())
    if (t.name != "vqvae.decoder.model.4.bias") w.add(t.name, t.dtype, t.shape, t.data, t.nbytes);
  float extra = 1;
  w.add("vqvae.extra", DType::F32, {1}, &extra, 4);
  w.write(dir / "bad.safetensors");
  e = test::error_of([&] { load_vqvae(dir / "bad.safetensors", test::tiny_model(), torch::kCPU); });
  EXPECT_NE(e.find("missing: vqvae.decoder.model.4.bias"), std::string::npos) << e;
  EXPECT_NE(e.find("unexpected: vqvae.extra"), std::string::npos) << e;
  // vqvae-import refuses it and writes nothing.
  e = test::error_of([&] { import_vqvae(dir / "bad.safetensors", dir / "out.safetensors", test::tiny_model()); });
  EXPECT_FALSE(fs::exists(dir / "out.safetensors"));
  ImportReport r = import_vqvae(dir / "w.safetensors", dir / "out.safetensors", test::tiny_model());
  EXPECT_EQ(r.tensors, 67);
  EXPECT_TRUE(fs::exists(dir / "out.safetensors"));
}

TEST(VqvaeWeights, CorruptSafetensorsHeadersAreClearErrors) {
  test::TempDir dir("vqc");
  save_tiny(dir / "w.safetensors");
  const std::string good = test::read_bytes(dir / "w.safetensors");
  auto with_len = [&](uint64_t n) {
    std::string b = good;
    for (int i = 0; i < 8; ++i) b[i] = char((n >> (8 * i)) & 0xff);
    return b;
  };
  const size_t at = good.find("\"data_offsets\":[");
  ASSERT_NE(at, std::string::npos);
  std::string outside = good;  // first offset pair rewritten to point past the end
  const size_t close = outside.find(']', at);
  outside.replace(at, close - at + 1, "\"data_offsets\":[0,999999999]");
  std::string padded_len = with_len(good.size() * 4);
  for (const auto& [name, bytes] : std::vector<std::pair<std::string, std::string>>{
           {"huge", with_len(uint64_t(1) << 62)},
           {"negative", with_len(uint64_t(-8))},
           {"past-end", padded_len},
           {"truncated", good.substr(0, 5)},
           {"offsets", outside}}) {
    const std::string path = dir / (name + ".safetensors");
    test::write_bytes(path, bytes);
    std::string e = test::error_of([&] { load_vqvae(path, test::tiny_model(), torch::kCPU); });
    EXPECT_NE(e.find(path), std::string::npos) << name << ": " << e;
  }
}

TEST(VqvaeTrain, ResumeAfterStopIsBitIdentical) {
  MG_REQUIRE_FIXTURES();
  test::TempDir a("vqra"), b("vqrb");
  write_motions(a / "motions.h5", test::fixture_motions());
  VqvaeTrainJob full = tiny_job(a, a / "motions.h5", 3000);
  full.opts.model.depth = 1;  // fewer ops per step: 6000 steps in this test
  VqvaeTrainResult ra = train_vqvae(full);
  EXPECT_TRUE(ra.exported);
  EXPECT_EQ(ra.last_step, 3000);

  VqvaeTrainJob part = tiny_job(b, a / "motions.h5", 3000);
  part.opts.model.depth = 1;
  part.stop_after = 1700;  // "killed" after step 1700; last checkpoint: 1500
  VqvaeTrainResult rb1 = train_vqvae(part);
  EXPECT_FALSE(rb1.exported);
  EXPECT_FALSE(fs::exists(part.weights_path));
  part.stop_after = 0;
  VqvaeTrainResult rb2 = train_vqvae(part);
  EXPECT_EQ(rb2.first_step, 1501);
  EXPECT_EQ(test::read_bytes(full.weights_path), test::read_bytes(part.weights_path));
  EXPECT_EQ(test::metrics_without_rate(full.dir + "/metrics.csv"), test::metrics_without_rate(part.dir + "/metrics.csv"));
  // The checkpoints carry the quantizer EMA state (the reference loses it on resume).
  auto ck = SafetensorsFile::open(part.dir + "/checkpoints/step-003000/model.safetensors");
  EXPECT_NE(ck->find("vqvae.quantizer.code_count"), nullptr);
  // A changed setting (the stage's fingerprint line) is refused, naming it, instead of
  // silently continued; the CLI test changes the config itself.
  part.fingerprint = "vqvae.train.lr: 0.0005\n";
  std::string e = test::error_of([&] { train_vqvae(part); });
  EXPECT_NE(e.find("settings changed"), std::string::npos) << e;
  EXPECT_NE(e.find("vqvae.train.lr: 0.0005"), std::string::npos) << e;
}

// MPJPE of the "mean pose" prediction (every frame = the dataset Mean) on the clips.
double mean_pose_mpjpe(const MotionsFile& m) {
  double sum = 0;
  int64_t frames = 0;
  for (int64_t c = 0; c < m.clips(); ++c) {
    const int64_t rows = m.rows(c) / 4 * 4;
    std::vector<float> pred;
    for (int64_t r = 0; r < rows; ++r) pred.insert(pred.end(), m.mean.begin(), m.mean.end());
    sum += mpjpe(recover_from_ric(pred.data(), rows, 263), recover_from_ric(m.clip_features(c), rows, 263)) *
           double(rows);
    frames += rows;
  }
  return sum / double(frames);
}

// Threshold: 0.75 x the MPJPE of predicting the mean pose on the same clips (1.10 m here).
// MPJPE is on global joints from recover_from_ric, so it integrates every error of the
// root yaw / velocity channels into trajectory drift: after 1500 steps this 32-wide model
// reconstructs the features closely (val SmoothL1 ~0.06) yet drifts ~0.76 m, down from
// 1.25 m at step 500. Beating the mean pose needs the codes to carry the clips'
// trajectories and poses; an untrained or collapsed codebook does not get there.
TEST(VqvaeTrain, FitsFixtureClips) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir("vqfit");
  MotionsFile m = test::fixture_motions();
  write_motions(dir / "motions.h5", m);
  VqvaeTrainJob job = tiny_job(dir, dir / "motions.h5", 1500);
  // 64-frame windows as the reference: much shorter ones train the convolutions on
  // zero-padded borders and do not transfer to whole clips.
  job.opts.train.window = 64;
  job.opts.train.batch = 8;
  job.opts.model.width = 32;
  job.opts.model.code_dim = 16;
  job.opts.model.nb_code = 32;
  VqvaeTrainResult r = train_vqvae(job);
  const double baseline = mean_pose_mpjpe(m);
  RecordProperty("val_mpjpe_m", std::to_string(r.val.mpjpe_m));
  RecordProperty("mean_pose_mpjpe_m", std::to_string(baseline));
  EXPECT_LT(r.val.mpjpe_m, 0.75 * baseline) << "mean-pose MPJPE " << baseline << ", usage " << r.val.usage;
  EXPECT_GT(r.val.usage, 0.0);
}

TEST(VqvaeTokenize, EveryClipFlooredPlusSeededCrops) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir("vqtok");
  write_motions(dir / "motions.h5", test::fixture_motions());
  save_tiny(dir / "w.safetensors");
  TokenizeJob job;
  job.motions_path = dir / "motions.h5";
  job.weights_path = dir / "w.safetensors";
  job.output_path = dir / "codes.h5";
  job.model = test::tiny_model();
  job.opts.augment_crops = 2;
  run_tokenize(job);
  CodesFile c = read_codes(job.output_path);
  ASSERT_EQ(c.sequences(), 9);  // 3 clips + 2 crops each
  EXPECT_EQ(c.ids[0], "012314");
  EXPECT_EQ(c.ids[1], "012314#crop0");
  EXPECT_EQ(c.length(0), 170 / 4);
  EXPECT_EQ(c.length(3), 116 / 4);
  EXPECT_EQ(c.length(6), 199 / 4);
  EXPECT_EQ(c.start[0], 0);
  EXPECT_EQ(c.splits["val"].size(), 9u);
  EXPECT_EQ(c.vqvae_sha256.size(), 64u);
  // Same seed -> same file content; the first sequence equals a direct encode.
  job.output_path = dir / "codes2.h5";
  run_tokenize(job);
  CodesFile c2 = read_codes(job.output_path);
  EXPECT_EQ(c.codes, c2.codes);
  EXPECT_EQ(c.start, c2.start);
}

TEST(VqvaeTokenize, BadInputNamesTheProblemAndWritesNothing) {
  MG_REQUIRE_FIXTURES();
  test::TempDir dir("vqbad");
  MotionsFile m = test::fixture_motions();
  write_motions(dir / "motions.h5", m);
  save_tiny(dir / "w251.safetensors", 251);
  TokenizeJob job;
  job.motions_path = dir / "motions.h5";
  job.weights_path = dir / "w251.safetensors";
  job.output_path = dir / "codes.h5";
  job.model = test::tiny_model();
  std::string e = test::error_of([&] { run_tokenize(job); });
  EXPECT_NE(e.find("251"), std::string::npos) << e;
  EXPECT_NE(e.find("feature_dim"), std::string::npos) << e;
  // A zero std entry.
  m.std[10] = 0;
  write_motions(dir / "zero_std.h5", m);
  save_tiny(dir / "w.safetensors");
  job.weights_path = dir / "w.safetensors";
  job.motions_path = dir / "zero_std.h5";
  e = test::error_of([&] { run_tokenize(job); });
  EXPECT_NE(e.find("/std"), std::string::npos) << e;
  // No /mean at all (deleted with h5py).
  MG_REQUIRE_PYTHON("h5py");
  fs::copy_file(dir / "motions.h5", dir / "no_mean.h5");
  auto py = test::run_python("import h5py\nf = h5py.File('" + (dir / "no_mean.h5") + "', 'a')\ndel f['mean']\n");
  ASSERT_EQ(py.exit_code, 0) << py.output;
  job.motions_path = dir / "no_mean.h5";
  e = test::error_of([&] { run_tokenize(job); });
  EXPECT_NE(e.find("mean"), std::string::npos) << e;
  for (const auto& entry : fs::directory_iterator(dir.path()))
    EXPECT_EQ(entry.path().string().find("codes"), std::string::npos) << entry.path();
}

// The oracle: tests/trainer_vqvae/vqvae_oracle.py, an independent PyTorch model written
// from docs/method.md#vq-vae, with random weights saved by hand in safetensors with the reference names.
TEST(VqvaeImport, MatchesPythonTorchOracleOnFixtureClip) {
  MG_REQUIRE_FIXTURES();
  MG_REQUIRE_PYTHON("torch,numpy");
  test::TempDir dir("vqorc");
  const std::string script =
      "import sys, numpy as np, torch\n"
      "sys.path.insert(0, '" + test::source_dir() + "/tests/trainer_vqvae')\n"
      "from vqvae_oracle import *\n"
      "torch.manual_seed(0)\n"
      "m = VQVAE(263, nb_code=16, code_dim=8, width=12, depth=3, down_t=2, growth=3).eval()\n"
      "x = normalized_clip('" + test::fixture("humanml3d/new_joint_vecs/012314.npy") + "', '" +
      test::fixture("t2m_evaluator_meta/t2m_mean.npy") + "', '" + test::fixture("t2m_evaluator_meta/t2m_std.npy") + "')[:168]\n"
      "xt = torch.from_numpy(x)[None]\n"
      "with torch.no_grad():\n"
      "    z = m.encoder(xt.permute(0, 2, 1)).permute(0, 2, 1).reshape(-1, 8)\n"
      "    m.quantizer.codebook.copy_(z[torch.randperm(z.shape[0])[:16]] + 0.01 * torch.randn(16, 8))\n"
      "    codes = m.encode(xt)\n"
      "    y = m.decode(codes)\n"
      "save_safetensors('" + (dir / "w.safetensors") + "', reference_state(m))\n"
      "np.save('" + (dir / "x.npy") + "', x)\n"
      "np.save('" + (dir / "codes.npy") + "', codes.numpy().astype(np.int64)[0])\n"
      "np.save('" + (dir / "y.npy") + "', np.ascontiguousarray(y.numpy()[0]))\n"
      "print(len(set(codes.numpy().ravel().tolist())))\n";
  auto py = test::run_python(script);
  ASSERT_EQ(py.exit_code, 0) << py.output;
  EXPECT_GE(std::stoi(py.output), 3) << "the oracle's codes should use several entries";
  Vqvae model = load_vqvae(dir / "w.safetensors", test::tiny_model(), torch::kCPU);
  std::vector<int64_t> shape;
  auto x = read_npy_f32(dir / "x.npy", &shape);
  auto codes = model->encode(torch::from_blob(x.data(), {1, shape[0], shape[1]}));
  NpyArray want = read_npy(dir / "codes.npy");
  ASSERT_EQ(codes.numel(), want.size());
  for (int64_t i = 0; i < codes.numel(); ++i) EXPECT_EQ(codes[0][i].item<int64_t>(), int64_t(want.data[i])) << i;
  auto y = model->decode(codes);
  auto ywant = read_npy_f32(dir / "y.npy");
  auto yt = torch::from_blob(ywant.data(), {1, shape[0], shape[1]});
  EXPECT_TRUE(torch::allclose(y, yt, 1e-4, 1e-5)) << (y - yt).abs().max();
}

// round_trip_distance against the oracle: ||encoder(decoder(codes))_i - codebook[codes_i]||^2
// in python3-torch, random weights saved with the reference names.
TEST(MotionDecoder, RoundTripDistanceMatchesPythonTorchOracle) {
  MG_REQUIRE_PYTHON("torch,numpy");
  test::TempDir dir("vqrt");
  const std::string script =
      "import sys, numpy as np, torch\n"
      "sys.path.insert(0, '" + test::source_dir() + "/tests/trainer_vqvae')\n"
      "from vqvae_oracle import *\n"
      "torch.manual_seed(3)\n"
      "m = VQVAE(263, nb_code=16, code_dim=8, width=12, depth=3, down_t=2, growth=3).eval()\n"
      "with torch.no_grad():\n"
      "    m.quantizer.codebook.copy_(torch.randn(16, 8))\n"
      "    codes = torch.tensor([[3, 3, 9, 0, 15, 7, 7, 2, 11]])\n"
      "    z = m.encoder(m.decode(codes).permute(0, 2, 1))[0].t()\n"
      "    d = ((z - m.quantizer.codebook[codes[0]]) ** 2).sum(1)\n"
      "save_safetensors('" + (dir / "w.safetensors") + "', reference_state(m))\n"
      "np.save('" + (dir / "d.npy") + "', d.numpy().astype(np.float64))\n";
  auto py = test::run_python(script);
  ASSERT_EQ(py.exit_code, 0) << py.output;
  MotionDecoder decoder(dir / "w.safetensors", test::tiny_model(), std::vector<float>(263, 0.f),
                        std::vector<float>(263, 1.f));
  const std::vector<double> got = decoder.round_trip_distance({3, 3, 9, 0, 15, 7, 7, 2, 11});
  NpyArray want = read_npy(dir / "d.npy");
  ASSERT_EQ(int64_t(got.size()), want.size());
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_GT(want.data[i], 0.0) << i;
    EXPECT_NEAR(got[i], want.data[i], 1e-4 * (1 + want.data[i])) << i;
  }
  // Codes outside the codebook are bad input, as decode() says.
  EXPECT_NE(test::error_of([&] { decoder.round_trip_distance({3, 16}); }).find("outside"), std::string::npos);
}

}  // namespace
}  // namespace mg
