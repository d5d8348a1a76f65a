// vqvae.train.conv_algorithm: auto: the per-CPU kernel choice "vqvae_winograd/2" picks
// the k3 convolutions' path, honours MOTIONGPT_KERNELS, draws no random numbers, and the
// path a run started with is recorded in its checkpoints and kept on resume, whatever the
// choice is then.
#include <gtest/gtest.h>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <tuple>

#include "checkpoints/safetensors/safetensors.h"
#include "checkpoints/store/manifest.h"
#include "core/error.h"
#include "core/json.h"
#include "tests/common/test_env.h"
#include "tests/trainer_vqvae/vqvae_test_util.h"
#include "trainer/runtime/kernel_choice.h"
#include "trainer/vqvae/vqvae_trainer.h"
#include "trainer/vqvae/winograd_conv1d.h"

namespace mg {
namespace {
namespace fs = std::filesystem;

// What the default logger writes during the scope.
class LogCapture {
 public:
  LogCapture() { spdlog::default_logger()->sinks().push_back(sink_); }
  ~LogCapture() {
    auto& sinks = spdlog::default_logger()->sinks();
    sinks.erase(std::remove(sinks.begin(), sinks.end(), sink_), sinks.end());
  }
  LogCapture(const LogCapture&) = delete;
  LogCapture& operator=(const LogCapture&) = delete;
  std::string text() const { return out_.str(); }

 private:
  std::ostringstream out_;
  std::shared_ptr<spdlog::sinks::ostream_sink_mt> sink_ = std::make_shared<spdlog::sinks::ostream_sink_mt>(out_);
};

// Every test with its own kernel cache and no verdict remembered from another test.
class VqvaeConvChoice : public ::testing::Test {
 protected:
  void SetUp() override { reset_kernel_choices(); }
  void TearDown() override { reset_kernel_choices(); }
  // MOTIONGPT_KERNELS=`kernels`, with the process's verdicts forgotten (a new process).
  void force(const std::string& kernels) {
    ::setenv("MOTIONGPT_KERNELS", kernels.c_str(), 1);
    reset_kernel_choices();
  }
  test::TempDir tmp_{"vqcc"};
  test::ScopedEnv cache_{"MOTIONGPT_KERNEL_CACHE", tmp_ / "kernels.json"};
  test::ScopedEnv kernels_{"MOTIONGPT_KERNELS", "auto"};
};

VqvaeTrainJob short_job(const std::string& dir, const std::string& motions) {
  VqvaeTrainJob j;
  j.motions_path = motions;
  j.dir = dir + "/vqvae";
  j.weights_path = dir + "/vqvae/vqvae.safetensors";
  j.opts.model = test::tiny_model();
  auto& t = j.opts.train;
  EXPECT_EQ(t.conv_algorithm, "auto");  // the default
  t.steps = 40;
  t.batch = 4;
  t.window = 16;
  t.lr = 1e-3;
  t.warmup_steps = 5;
  t.milestones = {30};
  t.log_every = 5;
  t.val_every = 20;
  t.checkpoint_every = 20;
  j.seed = 11;
  j.threads = 1;
  j.fingerprint = "vqvae.train.conv_algorithm: auto\n";
  return j;
}

// A short_job in `dir` "killed" after step 30 (its last checkpoint: 20), on the fixture
// motions written under `tmp`, ready to resume.
VqvaeTrainJob stopped_run(const std::string& dir, const test::TempDir& tmp) {
  write_motions(tmp / "motions.h5", test::fixture_motions());
  VqvaeTrainJob part = short_job(dir, tmp / "motions.h5");
  part.stop_after = 30;
  train_vqvae(part);
  part.stop_after = 0;
  return part;
}

std::string checkpoint_conv_algorithm(const VqvaeTrainJob& j, int step) {
  const std::string name = "step-" + std::string(6 - std::to_string(step).size(), '0') + std::to_string(step);
  const auto meta = SafetensorsFile::open(j.dir + "/checkpoints/" + name + "/model.safetensors")->metadata();
  const auto it = meta.find("conv_algorithm");
  return it == meta.end() ? "<none>" : it->second;
}

TEST_F(VqvaeConvChoice, AutoHonoursTheKernelOverride) {
  MG_REQUIRE_FIXTURES();
  write_motions(tmp_ / "motions.h5", test::fixture_motions());
  for (const auto& [kernels, algo] : {std::pair{"portable", "direct"}, std::pair{"fast", "winograd"}}) {
    force(kernels);
    EXPECT_EQ(winograd_training_pays(), std::string(kernels) == "fast");
    VqvaeTrainJob j = short_job(tmp_ / kernels, tmp_ / "motions.h5");
    j.opts.train.steps = 20;
    LogCapture log;
    train_vqvae(j);
    EXPECT_EQ(checkpoint_conv_algorithm(j, 20), algo) << kernels;
    EXPECT_NE(log.text().find(std::string("MOTIONGPT_KERNELS=") + kernels), std::string::npos) << log.text();
  }
  EXPECT_FALSE(fs::exists(tmp_ / "kernels.json")) << "the override decides without measuring";
  // A forced path is taken whatever the override says.
  VqvaeTrainJob j = short_job(tmp_ / "forced", tmp_ / "motions.h5");
  j.opts.train.steps = 20;
  j.opts.train.conv_algorithm = "direct";
  train_vqvae(j);
  EXPECT_EQ(checkpoint_conv_algorithm(j, 20), "direct");
}

// The measurement runs on constant operands: the global generator is where it was, so a
// run's weights do not depend on whether the cache existed. The verdict is cached.
TEST_F(VqvaeConvChoice, MeasuringDrawsNoRandomNumbersAndCaches) {
  torch::manual_seed(7);
  const torch::Tensor want = torch::randn({8});
  torch::manual_seed(7);
  const bool fast = winograd_training_pays();
  EXPECT_TRUE(torch::equal(torch::randn({8}), want));
  const Json cache = Json::parse(test::read_bytes(tmp_ / "kernels.json"));
  const Json& entry = cache.at(cpu_model_name()).at(kernel_choice_key("vqvae_winograd/2"));
  EXPECT_EQ(entry.at("fast").as_bool(), fast);
  EXPECT_GT(entry.at("portable_s").as_double(), 0.0);
  EXPECT_GT(entry.at("fast_s").as_double(), 0.0);
}

// A run stopped and resumed under the opposite override keeps the path its checkpoint
// records and ends bit-identical to the uninterrupted run, which differs from a run on
// the other path (the two round differently).
TEST_F(VqvaeConvChoice, ResumeKeepsTheRecordedPathUnderTheOppositeOverride) {
  MG_REQUIRE_FIXTURES();
  write_motions(tmp_ / "motions.h5", test::fixture_motions());
  std::map<std::string, std::string> full_weights;
  for (const auto& [start, then, algo] : {std::tuple{"fast", "portable", "winograd"},
                                          std::tuple{"portable", "fast", "direct"}}) {
    SCOPED_TRACE(std::string("started under ") + start);
    force(start);
    VqvaeTrainJob full = short_job(tmp_ / (std::string(start) + "_full"), tmp_ / "motions.h5");
    train_vqvae(full);
    full_weights[algo] = test::read_bytes(full.weights_path);

    VqvaeTrainJob part = short_job(tmp_ / (std::string(start) + "_part"), tmp_ / "motions.h5");
    part.stop_after = 30;  // "killed" after step 30; last checkpoint: 20
    train_vqvae(part);
    EXPECT_EQ(checkpoint_conv_algorithm(part, 20), algo);
    force(then);
    part.stop_after = 0;
    LogCapture log;
    VqvaeTrainResult r = train_vqvae(part);
    EXPECT_EQ(r.first_step, 21);
    EXPECT_NE(log.text().find("kept from " + part.dir + "/checkpoints/step-000020; auto would take " +
                              (std::string(algo) == "winograd" ? "direct" : "winograd")),
              std::string::npos)
        << log.text();
    EXPECT_EQ(checkpoint_conv_algorithm(part, 40), algo);
    EXPECT_EQ(test::read_bytes(full.weights_path), test::read_bytes(part.weights_path));
    EXPECT_EQ(test::metrics_without_rate(full.dir + "/metrics.csv"), test::metrics_without_rate(part.dir + "/metrics.csv"));
  }
  EXPECT_NE(full_weights["winograd"], full_weights["direct"]);
}

// Rewrites a checkpoint's model.safetensors with `metadata` (and its manifest).
void rewrite_model_metadata(const std::string& dir, int64_t step, const std::map<std::string, std::string>& metadata) {
  const std::string path = dir + "/model.safetensors";
  SafetensorsWriter w;
  {
    auto file = SafetensorsFile::open(path);
    for (const auto& t : file->tensors()) w.add(t.name, t.dtype, t.shape, t.data, t.nbytes);
    for (const auto& [k, v] : metadata) w.set_metadata(k, v);
    w.write(path + ".new");
  }
  fs::rename(path + ".new", path);
  fs::remove(dir + "/MANIFEST.json");
  write_checkpoint_manifest(dir, step);
}

// A checkpoint from before the record resumes with what the config resolves to (and
// records it from then on); a record that is neither path is refused, naming it.
TEST_F(VqvaeConvChoice, CheckpointWithoutTheRecordResumesWithTheConfiguredPath) {
  MG_REQUIRE_FIXTURES();
  force("fast");
  VqvaeTrainJob part = stopped_run(tmp_ / "old", tmp_);
  const std::string ck = part.dir + "/checkpoints/step-000020";
  rewrite_model_metadata(ck, 20, {{"conv_algorithm", "fft"}});
  std::string e = test::error_of([&] { train_vqvae(part); });
  EXPECT_NE(e.find(ck + "/model.safetensors"), std::string::npos) << e;
  EXPECT_NE(e.find("conv_algorithm"), std::string::npos) << e;
  rewrite_model_metadata(ck, 20, {});
  force("portable");
  LogCapture log;
  VqvaeTrainResult r = train_vqvae(part);
  EXPECT_EQ(r.first_step, 21);
  EXPECT_NE(log.text().find("does not record its conv_algorithm"), std::string::npos) << log.text();
  EXPECT_EQ(checkpoint_conv_algorithm(part, 40), "direct");
}

// A config that forces the other path than the checkpoint's is refused, naming the field
// (the resume fingerprint leaves the setting to the record), unless mismatches are allowed.
TEST_F(VqvaeConvChoice, AForcedChangeOfPathOnResumeIsRefused) {
  MG_REQUIRE_FIXTURES();
  force("fast");
  VqvaeTrainJob part = stopped_run(tmp_ / "forced", tmp_);
  part.opts.train.conv_algorithm = "direct";
  const std::string e = test::error_of([&] { train_vqvae(part); });
  EXPECT_NE(e.find("vqvae.train.conv_algorithm"), std::string::npos) << e;
  EXPECT_NE(e.find("trained with conv_algorithm winograd"), std::string::npos) << e;
  part.opts.train.allow_resume_mismatch = true;
  EXPECT_EQ(train_vqvae(part).first_step, 21);
  EXPECT_EQ(checkpoint_conv_algorithm(part, 40), "direct");
}

}  // namespace
}  // namespace mg
