#include "trainer/evaluator/evaluator_trainer.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "checkpoints/store/checkpoint_store.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"
#include "core/progress.h"
#include "core/random.h"
#include "core/sha256.h"
#include "dataprep/motion/normalization.h"
#include "dataprep/npy/npy.h"
#include "trainer/distributed/run_agreed.h"
#include "trainer/evaluator/evaluator_data.h"
#include "trainer/evaluator/matching_batch.h"
#include "trainer/evaluator/movement_decoder.h"
#include "trainer/runtime/compute_threads.h"
#include "trainer/runtime/device.h"
#include "trainer/training/adamw.h"
#include "trainer/training/flat_gradients.h"
#include "trainer/training/metrics_csv.h"
#include "trainer/training/resume.h"
#include "trainer/training/step_sampler.h"
#include "trainer/training/stop_signal.h"
#include "trainer/training/tensor_file.h"
#include "trainer/training/trainer_state.h"
#include "trainer/training/window_sampler.h"

namespace mg {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr const char* kRecipe = "evaluator-train";
// Streams of the run seed (core/random.h).
constexpr uint64_t kWindowStream = 11, kMatchStream = 12, kEvalOrderStream = 13;

const std::vector<std::string> kColumns = {"step",     "loss",     "recon",    "pos_dist",  "neg_dist",
                                           "lr",       "items_per_s", "val_top1", "val_top2", "val_top3",
                                           "val_mm_dist"};

// Summed with the gradients in each step's one allreduce, after them.
enum Extra : size_t { kLossSum = 0, kAuxA, kAuxB, kAuxC, kStopVotes, kExtras };

struct StepOutcome {
  double loss = 0, recon = 0, pos_dist = 0, neg_dist = 0, lr = 0;
  int64_t items = 0;
  bool stop = false;
};

EvaluatorDims dims_of(const EvaluatorTrainOptions& o, int64_t word_dim) {
  EvaluatorDims d;
  d.word_dim = word_dim;
  d.text_hidden = o.text_hidden;
  d.movement_hidden = o.movement_hidden;
  d.movement_latent = o.movement_latent;
  d.motion_hidden = o.motion_hidden;
  d.embedding = o.embedding;
  return d;
}

class Trainer {
 public:
  Trainer(const EvaluatorTrainJob& job, Communicator& comm, EvaluatorData& data);
  void resume();
  EvaluatorTrainResult run();

 private:
  int64_t total_steps() const { return o_.movement_steps + o_.steps; }
  StepOutcome movement_step(int64_t step);
  StepOutcome matching_step(int64_t step);
  StepOutcome sync_and_update(FlatGradients& grads, std::vector<float>& sync, AdamW& adam, double lr,
                              double scale_by);
  WordVectors current_vocab() const;
  RetrievalScore score(const std::vector<TextMotionPair>& pairs);
  std::optional<RetrievalScore> validate();
  std::vector<std::pair<std::string, torch::Tensor>> model_tensors() const;
  std::vector<std::pair<std::string, torch::Tensor>> exported_tensors() const;
  void save();
  void export_folder(EvaluatorTrainResult& result);

  const EvaluatorTrainJob& job_;
  const EvaluatorTrainOptions& o_;
  Communicator& comm_;
  EvaluatorData& data_;
  torch::Device device_;
  WordVectors vocab_;          // the words (and GloVe's vectors, or the initial ones)
  torch::Tensor table_;        // (V, word_dim) word vectors; trained unless GloVe
  T2mEvaluator net_;
  MovementDecoder decoder_{nullptr};
  std::vector<std::pair<std::string, torch::Tensor>> movement_params_, matching_params_;
  FlatGradients movement_grads_, matching_grads_;
  AdamW movement_adam_, matching_adam_;
  std::vector<float> movement_sync_, matching_sync_;  // (n + kExtras), allocated once
  WindowSampler windows_;
  EpochSampler pairs_;
  CheckpointStore store_;
  TrainerState state_;
  bool resumed_ = false;
};

std::vector<std::pair<std::string, torch::Tensor>> prefixed(const std::string& prefix, const torch::nn::Module& m) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& p : m.named_parameters()) out.emplace_back(prefix + p.key(), p.value());
  return out;
}

std::vector<std::pair<std::string, torch::Tensor>> net_params(const T2mEvaluator& net, const std::string& prefix) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (auto& [name, t] : net.named_tensors())
    if (name.rfind(prefix, 0) == 0) out.emplace_back(name, t);
  return out;
}

T2mEvaluator on_device(T2mEvaluator net, const torch::Device& d) {
  net.to(d);
  return net;
}

MovementDecoder on_device(MovementDecoder dec, const torch::Device& d) {
  dec->to(d);
  return dec;
}

SamplerOptions pair_sampler_options(const EvaluatorTrainJob& job, const Communicator& comm) {
  SamplerOptions s;
  s.seed = uint64_t(job.seed);
  s.global_batch = job.opts.global_batch;
  s.micro_batch = job.opts.micro_batch;
  s.world_size = comm.size();
  s.rank = comm.rank();
  s.section = "evaluator_train";
  return s;
}

Trainer::Trainer(const EvaluatorTrainJob& job, Communicator& comm, EvaluatorData& data)
    : job_(job), o_(job.opts), comm_(comm), data_(data), device_(resolve_device(job.device, comm.local_rank())),
      vocab_(data.vocab),
      table_(torch::from_blob(const_cast<float*>(vocab_.data().data()), {vocab_.size(), vocab_.dim()})
                 .clone().to(device_)),
      net_(on_device(T2mEvaluator(data.motions.feature_dim, dims_of(job.opts, vocab_.dim())), device_)),
      decoder_(on_device(MovementDecoder(o_.movement_latent, o_.movement_hidden, data.motions.feature_dim - 4),
                         device_)),
      movement_params_([&] {
        auto p = net_params(net_, "movement_encoder.");
        for (auto& d : prefixed("movement_decoder.", *decoder_)) p.push_back(d);
        return p;
      }()),
      matching_params_([&] {
        auto p = net_params(net_, "motion_encoder.");
        for (auto& t : net_params(net_, "text_encoder.")) p.push_back(t);
        if (data.learn_words) p.emplace_back("word_table", table_.set_requires_grad(true));
        return p;
      }()),
      movement_grads_(movement_params_), matching_grads_(matching_params_),
      movement_adam_(movement_params_, {0.9, 0.999, 1e-8, 0.0}), matching_adam_(matching_params_, {0.9, 0.999, 1e-8, 0.0}),
      movement_sync_(movement_grads_.size() + kExtras), matching_sync_(matching_grads_.size() + kExtras),
      windows_(data.window_clips, data.window_rows, o_.movement_window, o_.movement_batch,
               seed_for(uint64_t(job.seed), {kWindowStream})),
      pairs_(std::vector<int64_t>(data.train.size(), 1), pair_sampler_options(job, comm)),
      store_(job.output_dir + "/checkpoints", o_.keep_last) {
  if (o_.movement_batch % comm.size() != 0)
    throw bad_input("movement_batch " + std::to_string(o_.movement_batch) + " is not a multiple of the " +
                    std::to_string(comm.size()) + " ranks").field("evaluator_train.movement_batch");
  state_.recipe = kRecipe;
  state_.world_size = comm.size();
  state_.fingerprint = job.fingerprint + "world_size: " + std::to_string(comm.size()) +
                       "\nmotions_sha256: " + data.motions_sha256 + "\n";
}

std::vector<std::pair<std::string, torch::Tensor>> Trainer::model_tensors() const {
  auto t = net_.named_tensors();
  for (auto& d : prefixed("movement_decoder.", *decoder_)) t.push_back(d);
  t.emplace_back("word_table", table_);
  return t;
}

std::vector<std::pair<std::string, torch::Tensor>> Trainer::exported_tensors() const {
  auto t = net_.named_tensors();
  t.emplace_back("word_table", table_);
  return t;
}

void Trainer::resume() {
  const std::optional<std::string> dir = choose_checkpoint(
      parse_resume_policy(o_.resume, "evaluator_train.resume"), store_, "evaluator_train.resume", comm_);
  if (!dir) return;
  const std::string state_path = *dir + "/trainer_state.json";
  const TrainerState saved = TrainerState::from_json(read_file(state_path), state_path);
  check_resumable(saved, kRecipe, state_.fingerprint, o_.allow_resume_mismatch, *dir, "evaluator_train.resume");
  load_tensors(*dir + "/model.safetensors", model_tensors());
  movement_adam_.load(*dir + "/optimizer_movement.safetensors");
  matching_adam_.load(*dir + "/optimizer_matching.safetensors");
  state_.step = saved.step;
  state_.elapsed_s = saved.elapsed_s;
  state_.items_seen = saved.items_seen;
  state_.last = saved.last;
  resumed_ = true;
  if (comm_.is_root()) spdlog::info("evaluator-train: resumed from {} at step {}", *dir, state_.step);
}

StepOutcome Trainer::sync_and_update(FlatGradients& grads, std::vector<float>& sync, AdamW& adam, double lr,
                                     double scale_by) {
  const size_t n = grads.size();
  grads.gather(sync.data());
  sync[n + kStopVotes] = stop_requested() ? 1.0f : 0.0f;
  comm_.allreduce_sum(sync.data(), sync.size());
  StepOutcome out;
  out.stop = sync[n + kStopVotes] > 0;
  scale(sync.data(), n, float(scale_by));
  if (o_.grad_clip > 0) {
    const double norm = l2_norm(sync.data(), n);
    if (norm > o_.grad_clip) scale(sync.data(), n, float(o_.grad_clip / (norm + 1e-6)));
  }
  grads.scatter(sync.data());
  adam.step(lr);
  grads.zero();
  out.lr = lr;
  return out;
}

StepOutcome Trainer::movement_step(int64_t step) {
  torch::manual_seed(step_seed(job_.seed, comm_.rank(), step));  // dropout
  net_.movement()->train(true);
  const int dim = data_.motions.feature_dim, window = o_.movement_window;
  std::vector<WindowRef> mine;
  const std::vector<WindowRef> all = windows_.batch_at(step + 1);
  for (size_t i = size_t(comm_.rank()); i < all.size(); i += size_t(comm_.size())) mine.push_back(all[i]);
  auto x = torch::empty({int64_t(mine.size()), window, dim});
  for (size_t i = 0; i < mine.size(); ++i) {
    const float* src = data_.motions.clip_features(mine[i].clip) + mine[i].offset * dim;
    std::copy(src, src + int64_t(window) * dim, x.data_ptr<float>() + int64_t(i) * window * dim);
  }
  auto in = x.narrow(2, 0, dim - 4).to(device_);
  auto latent = net_.movement()->forward(in);   // (n, window/4, latent)
  auto recon = decoder_->forward(latent);       // (n, window, dim - 4)
  // Per-window means, summed over the rank's windows (divided by the batch after sync).
  auto l1 = (recon - in).abs().mean({1, 2}).sum();
  auto sparse = latent.abs().mean({1, 2}).sum();
  auto smooth = (latent.slice(1, 1) - latent.slice(1, 0, -1)).abs().mean({1, 2}).sum();
  auto loss = l1 + o_.sparsity * sparse + o_.smoothness * smooth;
  loss.backward();
  const size_t n = movement_grads_.size();
  movement_sync_[n + kLossSum] = float(loss.item<double>());
  movement_sync_[n + kAuxA] = float(l1.item<double>());
  StepOutcome out = sync_and_update(movement_grads_, movement_sync_, movement_adam_, o_.movement_lr,
                                    1.0 / o_.movement_batch);
  out.loss = movement_sync_[n + kLossSum] / o_.movement_batch;
  out.recon = movement_sync_[n + kAuxA] / o_.movement_batch;
  out.items = o_.movement_batch;
  return out;
}

StepOutcome Trainer::matching_step(int64_t step) {
  torch::manual_seed(step_seed(job_.seed, comm_.rank(), step));
  net_.movement()->train(false);  // frozen from here on
  const int64_t phase_step = step - o_.movement_steps;
  double loss_sum = 0, pos_sum = 0, neg_sum = 0, negatives = 0;
  const auto micro = pairs_.rank_micro_batches(phase_step);
  for (size_t a = 0; a < micro.size(); ++a) {
    const uint64_t group = uint64_t(a) * uint64_t(comm_.size()) + uint64_t(comm_.rank());
    SplitMix64 rng(uint64_t(job_.seed), {kMatchStream, uint64_t(phase_step), group});
    MatchingBatch b = make_matching_batch(data_.train, micro[a], data_.motions, vocab_, o_.max_frames, o_.max_words,
                                          &rng, device_);
    torch::Tensor movements;
    {
      torch::NoGradGuard no_grad;
      movements = net_.movement()->forward(b.motions.narrow(2, 0, b.motions.size(2) - 4));
    }
    const int64_t B = b.word_ids.size(0), W = b.word_ids.size(1);
    auto words = table_.index_select(0, b.word_ids.view({-1})).view({B, W, table_.size(1)});
    auto t = net_.text_embedding(words, b.pos, b.text_lengths);
    auto m = net_.motion_embedding(movements, b.lengths);
    ContrastiveSums s = contrastive_loss_sum(t, m, b, o_.margin);
    s.loss.backward();
    loss_sum += s.loss.item<double>();
    pos_sum += s.positive_distance;
    neg_sum += s.negative_distance;
    negatives += double(s.negatives);
  }
  const size_t n = matching_grads_.size();
  matching_sync_[n + kLossSum] = float(loss_sum);
  matching_sync_[n + kAuxA] = float(pos_sum);
  matching_sync_[n + kAuxB] = float(neg_sum);
  matching_sync_[n + kAuxC] = float(negatives);
  StepOutcome out = sync_and_update(matching_grads_, matching_sync_, matching_adam_, o_.lr, 1.0 / o_.global_batch);
  out.loss = matching_sync_[n + kLossSum] / o_.global_batch;
  out.pos_dist = matching_sync_[n + kAuxA] / o_.global_batch;
  out.neg_dist = matching_sync_[n + kAuxC] > 0 ? matching_sync_[n + kAuxB] / matching_sync_[n + kAuxC] : 0;
  out.items = o_.global_batch;
  return out;
}

WordVectors Trainer::current_vocab() const {
  auto t = table_.detach().to(torch::kCPU).contiguous();
  return WordVectors(vocab_.words(), std::vector<float>(t.data_ptr<float>(), t.data_ptr<float>() + t.numel()),
                     vocab_.dim());
}

RetrievalScore Trainer::score(const std::vector<TextMotionPair>& pairs) {
  TextMotionEvaluator ev(net_, data_.motions.mean, data_.motions.std, current_vocab(), device_);
  const std::vector<int64_t> order = evaluation_order(pairs, seed_for(uint64_t(job_.seed), {kEvalOrderStream}));
  std::vector<std::vector<float>> raw;
  std::vector<MotionView> views;
  std::vector<std::vector<TaggedWord>> texts;
  raw.reserve(order.size());
  for (int64_t i : order) {
    const TextMotionPair& p = pairs[size_t(i)];
    const RowRange c = crop_pair(p, o_.max_frames, nullptr);
    raw.push_back(raw_rows(data_.motions, p.motion, c));
    views.push_back({raw.back().data(), c.rows, data_.motions.feature_dim});
    texts.push_back(p.words);
  }
  auto tm = ev.embed_motions(views, o_.max_frames), tt = ev.embed_texts(texts, o_.max_words);
  net_.movement()->train(false);
  return score_retrieval(tt, tm, kRetrievalPool, "evaluator_train");
}

std::optional<RetrievalScore> Trainer::validate() {
  double v[4] = {0, 0, 0, 0};
  if (comm_.is_root()) {
    const RetrievalScore s = score(data_.val);
    v[0] = s.top1, v[1] = s.top2, v[2] = s.top3, v[3] = s.mm_dist;
  }
  comm_.broadcast(v, sizeof v, 0);
  RetrievalScore s;
  s.top1 = v[0], s.top2 = v[1], s.top3 = v[2], s.mm_dist = v[3];
  return s;
}

void Trainer::save() {
  if (comm_.is_root())
    store_.save(state_.step, [&](const std::string& dir) {
      save_tensors(dir + "/model.safetensors", model_tensors(), {{"step", std::to_string(state_.step)}});
      movement_adam_.save(dir + "/optimizer_movement.safetensors");
      matching_adam_.save(dir + "/optimizer_matching.safetensors");
      write_file_atomically(dir + "/trainer_state.json", state_.to_json());
    });
  comm_.barrier();
}

void Trainer::export_folder(EvaluatorTrainResult& result) {
  const std::string best = job_.output_dir + "/best.safetensors";
  if (std::filesystem::exists(best)) load_tensors(best, exported_tensors());
  result.best_step = state_.last.count("best_step") ? int64_t(state_.last.at("best_step")) : state_.step;
  result.val = score(data_.val);
  result.test = score(data_.test);
  const std::string dir = job_.output_dir;
  const EvaluatorFiles f = evaluator_files(dir);
  const EvaluatorDims& d = net_.dims();
  net_.save(f.weights, {{"feature_dim", std::to_string(data_.motions.feature_dim)},
                        {"best_step", std::to_string(result.best_step)},
                        {"motions_sha256", data_.motions_sha256},
                        {"words", data_.learn_words ? "learned" : "glove"},
                        {"config", job_.config_yaml}});
  const WordVectors words = current_vocab();
  write_npy_f32(f.vectors, words.data().data(), {words.size(), int64_t(words.dim())});
  std::string list;
  for (const auto& w : words.words()) list += w + "\n";
  write_file_atomically(f.words, list);
  const int64_t dim = data_.motions.feature_dim;
  write_npy_f32(f.mean, data_.motions.mean.data(), {dim});
  write_npy_f32(f.std, data_.motions.std.data(), {dim});
  auto scores = [](const RetrievalScore& s) {
    Json j = Json::object();
    j["r_precision_top1"] = s.top1;
    j["r_precision_top2"] = s.top2;
    j["r_precision_top3"] = s.top3;
    j["mm_dist"] = s.mm_dist;
    j["items"] = s.items;
    return j;
  };
  Json report = Json::object();
  report["format"] = "motiongpt.evaluator_report";
  report["version"] = 1;
  report["pool"] = kRetrievalPool;
  report["best_step"] = result.best_step;
  report["steps"] = state_.step;
  report["real_motions"] = Json::object();
  report["real_motions"]["val"] = scores(result.val);
  report["real_motions"]["test"] = scores(result.test);
  Json dims = Json::object();
  dims["word_dim"] = d.word_dim;
  dims["text_hidden"] = d.text_hidden;
  dims["movement_hidden"] = d.movement_hidden;
  dims["movement_latent"] = d.movement_latent;
  dims["motion_hidden"] = d.motion_hidden;
  dims["embedding"] = d.embedding;
  report["dims"] = dims;
  report["vocabulary"] = words.size();
  write_file_atomically(dir + "/report.json", report.dump(2) + "\n");
}

EvaluatorTrainResult Trainer::run() {
  const bool root = comm_.is_root();
  std::unique_ptr<MetricsCsv> metrics;
  if (root) {
    metrics = std::make_unique<MetricsCsv>(job_.output_dir + "/metrics.csv", kColumns, resumed_ ? state_.step : -1);
    spdlog::info("evaluator-train: {} train / {} val / {} test pairs, {} words ({}), {} ranks; {} movement + {} "
                 "matching steps", data_.train.size(), data_.val.size(), data_.test.size(), vocab_.size(),
                 data_.learn_words ? "learned" : "GloVe", comm_.size(), o_.movement_steps, o_.steps);
  }
  EvaluatorTrainResult result;
  std::optional<Progress> progress;
  if (root) progress.emplace("evaluator-train", total_steps() - state_.step, "steps");
  const auto start = Clock::now();
  const double elapsed_before = state_.elapsed_s;
  auto window_t0 = Clock::now();
  int64_t window_items = 0;
  while (state_.step < total_steps()) {
    const int64_t step = state_.step;
    const bool movement = step < o_.movement_steps;
    StepOutcome s = movement ? movement_step(step) : matching_step(step);
    ++state_.step;
    state_.items_seen += s.items;
    window_items += s.items;
    state_.elapsed_s = elapsed_before + seconds_since(start);
    state_.last["loss"] = s.loss;
    std::optional<RetrievalScore> val;
    const bool at_end = state_.step == total_steps();
    if (!movement && ((o_.val_every > 0 && state_.step % o_.val_every == 0) || at_end)) {
      val = validate();
      state_.last["val_top3"] = val->top3;
      const auto best = state_.last.find("best_val_top3");
      if (best == state_.last.end() || val->top3 > best->second) {
        state_.last["best_val_top3"] = val->top3;
        state_.last["best_step"] = double(state_.step);
        if (root) save_tensors(job_.output_dir + "/best.safetensors", exported_tensors(),
                               {{"step", std::to_string(state_.step)}});
      }
    }
    if (root) {
      progress->advance(1);
      const bool log = state_.step % o_.log_every == 0 || at_end || val;
      if (log) {
        const double rate = double(window_items) / std::max(1e-9, seconds_since(window_t0));
        metrics->append({double(state_.step), s.loss, movement ? std::optional<double>(s.recon) : std::nullopt,
                         movement ? std::nullopt : std::optional<double>(s.pos_dist),
                         movement ? std::nullopt : std::optional<double>(s.neg_dist), s.lr, rate,
                         val ? std::optional<double>(val->top1) : std::nullopt,
                         val ? std::optional<double>(val->top2) : std::nullopt,
                         val ? std::optional<double>(val->top3) : std::nullopt,
                         val ? std::optional<double>(val->mm_dist) : std::nullopt});
        progress->set_status(fmt::format("{} loss {:.4g}{}", movement ? "movement" : "matching", s.loss,
                                         val ? fmt::format(", val R@3 {:.3f}", val->top3) : ""));
        window_t0 = Clock::now();
        window_items = 0;
      }
    }
    const bool checkpoint = o_.checkpoint_every > 0 && state_.step % o_.checkpoint_every == 0;
    if (at_end || s.stop || checkpoint) save();
    if (s.stop && !at_end) {
      if (root) spdlog::warn("evaluator-train: stopped by a signal after step {}, checkpoint saved", state_.step);
      result.stopped_by_signal = true;
      result.steps_done = state_.step;
      return result;
    }
  }
  if (progress) progress->finish();
  result.steps_done = state_.step;
  if (root) export_folder(result);
  comm_.barrier();
  return result;
}

}  // namespace

EvaluatorFiles evaluator_files(const std::string& dir) {
  return {dir + "/evaluator.safetensors", dir + "/mean.npy", dir + "/std.npy", dir + "/word_vectors.npy",
          dir + "/words.txt"};
}

EvaluatorTrainResult train_evaluator(const EvaluatorTrainJob& job, Communicator& comm) {
  install_stop_handlers();
  set_compute_threads(threads_per_process(job.threads, comm.local_size()));
  std::unique_ptr<EvaluatorData> data;
  run_agreed(comm, [&] { data = std::make_unique<EvaluatorData>(load_evaluator_data(job)); });
  if (comm.is_root()) {
    make_dirs(job.output_dir);
    write_file_atomically(job.output_dir + "/config.yaml", job.config_yaml);
  }
  torch::manual_seed(uint64_t(job.seed));  // initial weights: the same on every rank
  std::unique_ptr<Trainer> trainer;
  run_agreed(comm, [&] {
    trainer = std::make_unique<Trainer>(job, comm, *data);
    trainer->resume();
  });
  try {
    return trainer->run();
  } catch (const std::exception& e) {
    end_job_on_error(comm, e);
    throw;
  }
}

}  // namespace mg
