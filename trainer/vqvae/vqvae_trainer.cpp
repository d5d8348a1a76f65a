#include "trainer/vqvae/vqvae_trainer.h"

#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <utility>

#include "checkpoints/store/checkpoint_store.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/file_digest_cache.h"
#include "core/random.h"
#include "core/sha256.h"
#include "dataprep/h5/motions_file.h"
#include "dataprep/motion/recovery.h"
#include "trainer/runtime/compute_threads.h"
#include "trainer/runtime/device.h"
#include "trainer/runtime/kernel_choice.h"
#include "trainer/training/adamw.h"
#include "trainer/training/lr_schedule.h"
#include "trainer/training/metrics_csv.h"
#include "trainer/training/resume.h"
#include "trainer/training/stop_signal.h"
#include "trainer/training/trainer_state.h"
#include "dataprep/motion/normalization.h"
#include "trainer/vqvae/vqvae_model.h"
#include "trainer/vqvae/vqvae_weights.h"
#include "trainer/vqvae/winograd_conv1d.h"
#include "trainer/training/window_sampler.h"

namespace mg {
namespace fs = std::filesystem;
namespace F = torch::nn::functional;

namespace {

// motions.h5 with its features normalized in place, and the clips each phase uses.
struct TrainData {
  MotionsFile m;
  std::string sha256;
  std::vector<int64_t> train_clips, train_rows;  // train split, rows >= window
  std::vector<int64_t> val_clips;                // val split, rows >= downsample
};

TrainData load_data(const VqvaeTrainJob& job) {
  const auto& t = job.opts.train;
  const int ds = job.opts.model.downsample();
  if (t.window < ds || t.window % ds != 0)
    throw bad_input("window " + std::to_string(t.window) + " must be a positive multiple of " +
                    std::to_string(ds) + " frames per code").field("vqvae.train.window");
  TrainData d;
  d.m = read_motions(job.motions_path);
  d.sha256 = cached_sha256_file(job.motions_path);
  check_stats(d.m.mean, d.m.std, d.m.feature_dim, job.motions_path);
  normalize_rows(d.m.features.data(), d.m.offsets.back(), d.m.feature_dim, d.m.mean, d.m.std);
  for (int32_t c : d.m.splits.at("train"))
    if (d.m.rows(c) >= t.window) {
      d.train_clips.push_back(c);
      d.train_rows.push_back(d.m.rows(c));
    }
  for (int32_t c : d.m.splits.at("val"))
    if (d.m.rows(c) >= ds && (t.val_max_clips == 0 || int(d.val_clips.size()) < t.val_max_clips))
      d.val_clips.push_back(c);
  if (d.train_clips.empty())
    throw bad_input("no train clip has at least " + std::to_string(t.window) + " frames")
        .file(job.motions_path).field("/splits/train").hint("lower vqvae.train.window");
  spdlog::info("vqvae-train: {} train clips (>= {} frames), {} val clips, feature dim {}",
               d.train_clips.size(), t.window, d.val_clips.size(), d.m.feature_dim);
  return d;
}

constexpr const char* kRecipe = "vqvae-train";

// metrics.csv columns (validation columns are empty between validations).
const std::vector<std::string> kMetricColumns = {"step", "loss", "recon", "commit", "vel", "perplexity", "lr",
                                                 "windows_per_s", "val_recon", "val_mpjpe_m", "val_usage",
                                                 "val_perplexity"};

// The settings that decide the weights: the stage's text plus the data actually read.
std::string run_fingerprint(const VqvaeTrainJob& job, const TrainData& d) {
  return job.fingerprint + "feature_dim: " + std::to_string(d.m.feature_dim) + "\nmotions_sha256: " + d.sha256 + "\n";
}

LrSchedule schedule_of(const VqvaeTrainOptions& t) {
  LrSchedule s;
  s.lr = t.lr;
  s.warmup_steps = t.warmup_steps;
  s.decay = LrSchedule::Decay::MultiStep;
  s.milestones.assign(t.milestones.begin(), t.milestones.end());
  s.gamma = t.gamma;
  return s;
}

torch::Tensor make_batch(const TrainData& d, const std::vector<WindowRef>& refs, int window,
                         const torch::Device& dev) {
  const int dim = d.m.feature_dim;
  auto x = torch::empty({int64_t(refs.size()), window, dim});  // (N, T, F)
  float* out = x.data_ptr<float>();
  for (size_t i = 0; i < refs.size(); ++i) {
    const float* src = d.m.clip_features(refs[i].clip) + refs[i].offset * dim;
    std::copy(src, src + int64_t(window) * dim, out + i * int64_t(window) * dim);
  }
  return x.to(dev);
}

struct Losses {
  torch::Tensor total, recon, vel;
};

Losses losses(const VqForward& out, const torch::Tensor& x, const VqvaeTrainOptions& t, int dim) {
  Losses l;
  l.recon = F::smooth_l1_loss(out.recon, x);
  if (t.vel_loss == "velocity") {
    auto dr = out.recon.slice(1, 1) - out.recon.slice(1, 0, -1);  // (N, T-1, F)
    auto dx = x.slice(1, 1) - x.slice(1, 0, -1);
    l.vel = F::smooth_l1_loss(dr, dx);
  } else {  // "ric_positions": the reference's slice [4 : 4 + 3(J-1)]
    const int64_t end = 4 + 3 * ((dim + 1) / 12 - 1);
    l.vel = F::smooth_l1_loss(out.recon.slice(2, 4, end), x.slice(2, 4, end));
  }
  l.total = l.recon + t.commit_weight * out.commit + t.vel_weight * l.vel;
  return l;
}

VqvaeValMetrics validate(Vqvae& model, const TrainData& d, const torch::Device& dev) {
  torch::NoGradGuard no_grad;
  model->eval();
  VqvaeValMetrics v;
  const int dim = d.m.feature_dim, ds = model->opts.downsample();
  double recon_sum = 0, mpjpe_sum = 0;
  int64_t values = 0, frames = 0;
  std::vector<int64_t> counts(model->opts.nb_code, 0);
  for (int64_t c : d.val_clips) {
    const int64_t rows = d.m.rows(c) / ds * ds;
    std::vector<float> gt(d.m.clip_features(c), d.m.clip_features(c) + rows * dim);
    auto x = torch::from_blob(gt.data(), {1, rows, dim}).to(dev);
    VqForward out = model->forward(x);
    recon_sum += F::smooth_l1_loss(out.recon, x, F::SmoothL1LossFuncOptions().reduction(torch::kSum))
                     .item<double>();
    values += rows * dim;
    auto rec = out.recon.to(torch::kCPU).contiguous();
    std::vector<float> pred(rec.data_ptr<float>(), rec.data_ptr<float>() + rows * dim);
    denormalize_rows(gt.data(), rows, dim, d.m.mean, d.m.std);
    denormalize_rows(pred.data(), rows, dim, d.m.mean, d.m.std);
    mpjpe_sum += mpjpe(recover_from_ric(pred.data(), rows, dim), recover_from_ric(gt.data(), rows, dim)) *
                 double(rows);
    frames += rows;
    auto codes = out.codes.to(torch::kCPU);
    for (int64_t i = 0; i < codes.numel(); ++i) ++counts[codes.data_ptr<int64_t>()[i]];
  }
  model->train();
  v.clips = int64_t(d.val_clips.size());
  if (values == 0) return v;
  v.recon = recon_sum / double(values);
  v.mpjpe_m = mpjpe_sum / double(frames);
  int64_t used = 0, total = 0;
  for (int64_t n : counts) { used += n > 0; total += n; }
  v.usage = double(used) / double(counts.size());
  double h = 0;
  for (int64_t n : counts)
    if (n > 0) h -= double(n) / double(total) * std::log(double(n) / double(total) + 1e-7);
  v.perplexity = std::exp(h);
  return v;
}

// The model.safetensors metadata key of a checkpoint that records the convolution path
// the run trained with ("winograd" | "direct").
constexpr const char* kConvAlgorithmKey = "conv_algorithm";

// A resumed checkpoint: its state, and the path it trained with ("" when it predates the
// record).
struct Restored {
  TrainerState state;
  std::string dir;             // "" for a fresh start
  std::string conv_algorithm;
};

// The checkpoint `resume` asks for, restored into model + optimizer, or a fresh state
// (step 0).
Restored restore(const VqvaeTrainJob& job, const CheckpointStore& store, const std::string& fingerprint,
                 Vqvae& model, AdamW& opt) {
  Restored r;
  r.state.recipe = kRecipe;
  r.state.fingerprint = fingerprint;
  const std::optional<std::string> dir =
      choose_checkpoint(parse_resume_policy(job.opts.train.resume, "vqvae.train.resume"), store, "vqvae.train.resume");
  if (!dir) return r;
  const std::string state_path = *dir + "/trainer_state.json";
  r.state = TrainerState::from_json(read_file(state_path), state_path);
  check_resumable(r.state, kRecipe, fingerprint, job.opts.train.allow_resume_mismatch, *dir, "vqvae.train.resume");
  const std::string model_path = *dir + "/model.safetensors";
  const std::map<std::string, std::string> meta = load_model_state(model, model_path);
  if (auto it = meta.find(kConvAlgorithmKey); it != meta.end()) {
    if (it->second != "winograd" && it->second != "direct")
      throw bad_input("conv_algorithm '" + it->second + "' is neither winograd nor direct")
          .file(model_path).field(kConvAlgorithmKey);
    r.conv_algorithm = it->second;
  }
  opt.load(*dir + "/optimizer.safetensors");
  if (opt.steps_taken() != r.state.step)
    throw bad_input("optimizer steps differ from trainer_state.json").file(*dir + "/optimizer.safetensors");
  spdlog::info("vqvae-train: resumed from {} (step {})", *dir, r.state.step);
  r.state.fingerprint = fingerprint;
  r.dir = *dir;
  return r;
}

// What vqvae.train.conv_algorithm resolves to on this machine, with the reason.
std::pair<std::string, std::string> configured_conv_algorithm(const VqvaeTrainOptions& t, const torch::Device& dev) {
  if (t.conv_algorithm != "auto") return {t.conv_algorithm, "vqvae.train.conv_algorithm: " + t.conv_algorithm};
  if (!dev.is_cpu()) return {"direct", "conv_algorithm auto on " + dev.str() + ": winograd_conv1d runs on CPUs only"};
  return {winograd_training_pays() ? "winograd" : "direct", "conv_algorithm auto, " + kernel_choice_basis()};
}

// The path the run trains with: a resumed checkpoint's record wins over "auto", since the
// two paths round differently and the kernel choice may differ on this CPU.
std::string conv_algorithm_for(const VqvaeTrainJob& job, const torch::Device& dev, const Restored& r) {
  const auto [now, why] = configured_conv_algorithm(job.opts.train, dev);
  std::string algo = now, reason = why;
  if (!r.dir.empty() && r.conv_algorithm.empty()) {
    spdlog::warn("vqvae-train: {} does not record its conv_algorithm (an older checkpoint): resuming with the "
                 "configured path, exact only if the run trained with it", r.dir);
  } else if (!r.dir.empty() && job.opts.train.conv_algorithm == "auto") {
    algo = r.conv_algorithm;
    reason = "kept from " + r.dir + (algo == now ? "" : "; auto would take " + now + " here: " + why);
  } else if (!r.dir.empty() && r.conv_algorithm != now) {
    // The resume fingerprint leaves the setting out (the record keeps "auto" exact), so
    // a forced change of path is refused here, as any other changed setting is.
    if (!job.opts.train.allow_resume_mismatch)
      throw bad_input(r.dir + " trained with conv_algorithm " + r.conv_algorithm + ", the config forces " + now +
                      ": the continuation would not be exact")
          .field("vqvae.train.conv_algorithm")
          .hint("use auto (keeps the recorded path), or vqvae.train.allow_resume_mismatch: true");
    spdlog::warn("vqvae-train: {} trained with {}, this run forces {}: the continuation is not exact", r.dir,
                 r.conv_algorithm, now);
  }
  spdlog::info("vqvae-train: k3 convolutions train through {} ({})",
               algo == "winograd" ? "winograd_conv1d" : "torch::conv1d", reason);
  return algo;
}

VqvaeValMetrics val_from(const std::map<std::string, double>& last) {
  VqvaeValMetrics v;
  auto get = [&](const char* k) { auto it = last.find(k); return it == last.end() ? 0.0 : it->second; };
  v.recon = get("val_recon");
  v.mpjpe_m = get("val_mpjpe_m");
  v.usage = get("val_usage");
  v.perplexity = get("val_perplexity");
  return v;
}

std::map<std::string, std::string> export_metadata(const VqvaeTrainJob& job, const TrainData& d,
                                                   int64_t step) {
  const auto& m = job.opts.model;
  return {{"feature_dim", std::to_string(d.m.feature_dim)}, {"nb_code", std::to_string(m.nb_code)},
          {"code_dim", std::to_string(m.code_dim)},          {"width", std::to_string(m.width)},
          {"depth", std::to_string(m.depth)},                {"down_t", std::to_string(m.down_t)},
          {"stride_t", std::to_string(m.stride_t)},          {"dilation_growth", std::to_string(m.dilation_growth)},
          {"reverse_dilation", m.reverse_dilation ? "true" : "false"},
          {"steps", std::to_string(step)},                   {"motions_sha256", d.sha256},
          {"dataset", d.m.dataset},                          {"config", job.config_yaml}};
}

}  // namespace

VqvaeTrainResult train_vqvae(const VqvaeTrainJob& job) {
  const auto& t = job.opts.train;
  install_stop_handlers();
  set_compute_threads(threads_per_process(job.threads, 1));
  const torch::Device dev = resolve_device(job.device);
  TrainData d = load_data(job);
  const std::string fp = run_fingerprint(job, d);

  torch::manual_seed(job.seed);  // initial weights; nothing else draws from this stream
  Vqvae model(d.m.feature_dim, job.opts.model);
  model->to(dev);
  model->train();
  std::vector<std::pair<std::string, torch::Tensor>> params;
  for (const auto& p : model->named_parameters()) params.emplace_back("vqvae." + p.key(), p.value());
  AdamW opt(params, {t.beta1, t.beta2, t.eps, t.weight_decay});
  const LrSchedule schedule = schedule_of(t);

  make_dirs(job.dir);
  CheckpointStore store(job.dir + "/checkpoints", t.keep_checkpoints);
  VqvaeTrainResult res;
  Restored restored = restore(job, store, fp, model, opt);
  TrainerState& state = restored.state;
  const std::string conv_algorithm = conv_algorithm_for(job, dev, restored);
  set_winograd(model, conv_algorithm == "winograd");
  const int64_t start = state.step;
  res.first_step = start + 1;
  res.last_step = start;
  res.last_loss = state.last.count("loss") ? state.last.at("loss") : 0.0;
  res.val = val_from(state.last);
  MetricsCsv metrics(job.dir + "/metrics.csv", kMetricColumns, start);
  WindowSampler sampler(d.train_clips, d.train_rows, t.window, t.batch, job.seed);
  const uint64_t noise_seed = seed_for(job.seed, {3});
  const int64_t last = job.stop_after > 0 ? std::min<int64_t>(job.stop_after, t.steps) : t.steps;
  auto save = [&](int64_t step) {
    store.save(step, [&](const std::string& dir) {
      save_model_state(model, dir + "/model.safetensors", {{kConvAlgorithmKey, conv_algorithm}});
      opt.save(dir + "/optimizer.safetensors");
      write_file_atomically(dir + "/trainer_state.json", state.to_json());
    });
  };

  Progress progress("vqvae-train", std::max<int64_t>(0, last - start) * t.batch, "windows");
  const auto session_t0 = std::chrono::steady_clock::now();
  const double elapsed_before = state.elapsed_s;
  auto window_t0 = session_t0;
  int64_t window_steps = 0;
  for (int64_t step = start + 1; step <= last; ++step) {
    auto x = make_batch(d, sampler.batch_at(step), t.window, dev);
    const double lr = schedule.at(step - 1);
    opt.zero_grad();
    VqForward out = model->forward(x, seed_for(noise_seed, {uint64_t(step)}));
    Losses l = losses(out, x, t, d.m.feature_dim);
    l.total.backward();
    opt.step(lr);
    progress.advance(t.batch);
    ++window_steps;
    state.step = step;
    state.items_seen += t.batch;
    state.epoch = (step * t.batch) / sampler.eligible();
    state.elapsed_s = elapsed_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - session_t0).count();

    const bool log = step % t.log_every == 0 || step == t.steps;
    const bool val = !d.val_clips.empty() && ((t.val_every > 0 && step % t.val_every == 0) || step == t.steps);
    if (log || val) {
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - window_t0).count();
      res.last_loss = l.total.item<double>();
      state.last["loss"] = res.last_loss;
      std::vector<std::optional<double>> row = {double(step), res.last_loss, l.recon.item<double>(),
                                                out.commit.item<double>(), l.vel.item<double>(), out.perplexity, lr,
                                                double(window_steps * t.batch) / secs};
      progress.set_status(fmt::format("loss {:.5g} ppl {:.4g}", res.last_loss, out.perplexity));
      if (val) {
        res.val = validate(model, d, dev);
        state.last["val_recon"] = res.val.recon;
        state.last["val_mpjpe_m"] = res.val.mpjpe_m;
        state.last["val_usage"] = res.val.usage;
        state.last["val_perplexity"] = res.val.perplexity;
        row.insert(row.end(), {res.val.recon, res.val.mpjpe_m, res.val.usage, res.val.perplexity});
        spdlog::info("vqvae-train step {}: val recon {:.4f}, MPJPE {:.4f} m, codebook usage {:.1f}%, perplexity {:.1f}",
                     step, res.val.recon, res.val.mpjpe_m, 100 * res.val.usage, res.val.perplexity);
      } else {
        row.insert(row.end(), 4, std::nullopt);
      }
      metrics.append(row);
      window_t0 = std::chrono::steady_clock::now();
      window_steps = 0;
    }
    res.last_step = step;
    if (job.stop_after > 0 && step == job.stop_after && step < t.steps) {
      spdlog::info("vqvae-train: stopping after step {} (--stop-after), no export", step);
      return res;
    }
    if (stop_requested() && step < t.steps) {
      save(step);
      spdlog::warn("vqvae-train: stopped by a signal after step {}, checkpoint saved", step);
      res.stopped_by_signal = true;
      return res;
    }
    if (step % t.checkpoint_every == 0 || step == t.steps) save(step);
  }
  progress.finish();
  make_dirs(fs::path(job.weights_path).parent_path().string());
  save_reference_weights(model, job.weights_path, export_metadata(job, d, res.last_step));
  res.exported = true;
  spdlog::info("vqvae-train: wrote {} (step {})", job.weights_path, res.last_step);
  return res;
}

}  // namespace mg
