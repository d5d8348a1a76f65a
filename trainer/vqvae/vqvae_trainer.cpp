#include "trainer/vqvae/vqvae_trainer.h"

#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>

#include "checkpoints/store/checkpoint_store.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/file_digest_cache.h"
#include "core/sha256.h"
#include "dataprep/h5/motions_file.h"
#include "dataprep/motion/recovery.h"
#include "trainer/vqvae/motion_norm.h"
#include "trainer/vqvae/vqvae_model.h"
#include "trainer/vqvae/vqvae_train_state.h"
#include "trainer/vqvae/vqvae_weights.h"
#include "trainer/vqvae/window_sampler.h"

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

// What must be equal for a checkpoint to be continued by this run.
std::string fingerprint(const VqvaeTrainJob& job, const TrainData& d) {
  const auto& m = job.opts.model;
  const auto& t = job.opts.train;
  std::string s = "vqvae-train v1 seed " + std::to_string(job.seed) + " dim " +
                  std::to_string(d.m.feature_dim) + " motions " + d.sha256;
  for (int v : {m.nb_code, m.code_dim, m.width, m.depth, m.down_t, m.stride_t, m.dilation_growth,
                int(m.reverse_dilation), t.batch, t.window, t.warmup_steps})
    s += " " + std::to_string(v);
  for (double v : {m.mu, t.lr, t.beta1, t.beta2, t.eps, t.weight_decay, t.gamma, t.commit_weight,
                   t.vel_weight})
    s += " " + std::to_string(v);
  for (int v : t.milestones) s += " m" + std::to_string(v);
  return sha256_hex(s + " " + t.vel_loss);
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

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.7g", v);
  return buf;
}

// Restores the checkpoint `resume` asks for; returns its step (0 = fresh start).
int64_t restore(const VqvaeTrainJob& job, CheckpointStore& store, const std::string& fp,
                Vqvae& model, AdamW& opt) {
  std::optional<std::string> dir;
  if (job.resume == "auto") {
    dir = store.latest_valid();
  } else if (job.resume == "none") {
    std::error_code ec;
    if (!store.list().empty()) spdlog::warn("vqvae-train: --resume none: removing {}", store.root());
    fs::remove_all(store.root(), ec);
  } else {
    const std::string why = CheckpointStore::verify(job.resume);
    if (!why.empty()) throw bad_input("not a valid checkpoint: " + why).file(job.resume);
    dir = job.resume;
  }
  if (!dir) return 0;
  TrainerState st = read_trainer_state(*dir);
  if (st.fingerprint != fp)
    throw bad_input("checkpoint was made with a different model, data, seed or optimizer config")
        .file(*dir).hint("use --resume none to start over, or restore the config it was made with");
  read_checkpoint(*dir, model, opt);
  spdlog::info("vqvae-train: resumed from {} (step {})", *dir, st.step);
  return st.step;
}

torch::Device pick_device(const std::string& name) {
  if (name == "cuda") {
    if (!torch::cuda::is_available())
      throw bad_input("CUDA is not available in this build or machine").field("run.device");
    return torch::Device(torch::kCUDA);
  }
  return torch::Device(torch::kCPU);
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
  if (job.threads > 0) torch::set_num_threads(job.threads);
  const torch::Device dev = pick_device(job.device);
  TrainData d = load_data(job);
  const std::string fp = fingerprint(job, d);

  torch::manual_seed(job.seed);  // initial weights; nothing else draws from this stream
  Vqvae model(d.m.feature_dim, job.opts.model);
  model->to(dev);
  model->train();
  set_winograd(model, t.conv_algorithm == "winograd");
  std::vector<std::pair<std::string, torch::Tensor>> params;
  for (const auto& p : model->named_parameters()) params.emplace_back("vqvae." + p.key(), p.value());
  AdamW opt(params, t.beta1, t.beta2, t.eps, t.weight_decay);

  make_dirs(job.dir);
  CheckpointStore store(job.dir + "/checkpoints", t.keep_checkpoints);
  VqvaeTrainResult res;
  const int64_t start = restore(job, store, fp, model, opt);
  res.first_step = start + 1;
  MetricsCsv metrics(job.dir + "/metrics.csv", start);
  WindowSampler sampler(d.train_clips, d.train_rows, t.window, t.batch, job.seed);
  const uint64_t noise_seed = mix_seed(job.seed, 3);
  const int64_t last = job.stop_after > 0 ? std::min<int64_t>(job.stop_after, t.steps) : t.steps;

  Progress progress("vqvae-train", std::max<int64_t>(0, last - start) * t.batch, "windows");
  auto window_t0 = std::chrono::steady_clock::now();
  int64_t window_steps = 0;
  for (int64_t step = start + 1; step <= last; ++step) {
    auto x = make_batch(d, sampler.batch_at(step), t.window, dev);
    const double lr = vqvae_lr_at(step, t.lr, t.warmup_steps, t.milestones, t.gamma);
    opt.zero_grad();
    VqForward out = model->forward(x, mix_seed(noise_seed, uint64_t(step)));
    Losses l = losses(out, x, t, d.m.feature_dim);
    l.total.backward();
    opt.step(step, lr);
    progress.advance(t.batch);
    ++window_steps;

    const bool log = step % t.log_every == 0 || step == t.steps;
    const bool val = !d.val_clips.empty() && ((t.val_every > 0 && step % t.val_every == 0) || step == t.steps);
    if (log || val) {
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - window_t0).count();
      res.last_loss = l.total.item<double>();
      std::vector<std::string> row = {std::to_string(step), num(res.last_loss), num(l.recon.item<double>()),
                                      num(out.commit.item<double>()), num(l.vel.item<double>()),
                                      num(out.perplexity), num(lr), num(double(window_steps * t.batch) / secs)};
      progress.set_status("loss " + num(res.last_loss) + " ppl " + num(out.perplexity));
      if (val) {
        res.val = validate(model, d, dev);
        row.insert(row.end(), {num(res.val.recon), num(res.val.mpjpe_m), num(res.val.usage), num(res.val.perplexity)});
        spdlog::info("vqvae-train step {}: val recon {:.4f}, MPJPE {:.4f} m, codebook usage {:.1f}%, perplexity {:.1f}",
                     step, res.val.recon, res.val.mpjpe_m, 100 * res.val.usage, res.val.perplexity);
      } else {
        row.insert(row.end(), 4, "");
      }
      metrics.row(row);
      window_t0 = std::chrono::steady_clock::now();
      window_steps = 0;
    }
    res.last_step = step;
    if (job.stop_after > 0 && step == job.stop_after && step < t.steps) {
      spdlog::info("vqvae-train: stopping after step {} (--stop-after), no export", step);
      return res;
    }
    if (step % t.checkpoint_every == 0 || step == t.steps)
      store.save(step, [&](const std::string& dir) {
        write_checkpoint_files(dir, model, opt, {step, fp, d.m.feature_dim});
      });
  }
  progress.finish();
  res.last_step = std::max<int64_t>(res.last_step, start);
  make_dirs(fs::path(job.weights_path).parent_path().string());
  save_reference_weights(model, job.weights_path, export_metadata(job, d, res.last_step));
  res.exported = true;
  spdlog::info("vqvae-train: wrote {} (step {})", job.weights_path, res.last_step);
  return res;
}

}  // namespace mg
