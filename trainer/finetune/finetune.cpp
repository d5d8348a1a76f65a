#include "trainer/finetune/finetune.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <chrono>
#include <filesystem>
#include <optional>

#include "checkpoints/store/checkpoint_store.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/random.h"
#include "trainer/distributed/run_agreed.h"
#include "trainer/finetune/finetune_setup.h"
#include "trainer/finetune/micro_batch.h"
#include "trainer/training/step_sampler.h"
#include "trainer/llama/llama_model.h"
#include "trainer/llama/peft_adapter.h"
#include "trainer/runtime/compute_threads.h"
#include "trainer/training/adamw.h"
#include "trainer/training/flat_gradients.h"
#include "trainer/training/lr_schedule.h"
#include "trainer/training/metrics_csv.h"
#include "trainer/training/resume.h"
#include "trainer/training/stop_signal.h"
#include "trainer/training/tensor_file.h"
#include "trainer/training/trainer_state.h"

namespace mg {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The values summed with the gradients in the step's single allreduce, after the n
// gradient floats: exact integers in fp32 up to 2^24 tokens per step.
enum Extra : size_t { kLossTokens = 0, kLossSum, kRealTokens, kStopVotes, kExtras };

struct StepOutcome {
  double loss = 0, grad_norm = 0, lr = 0, allreduce_s = 0;
  int64_t real_tokens = 0;   // all ranks
  bool stop = false;         // some rank got SIGTERM/SIGINT
};

constexpr const char* kRecipe = "finetune";
// Keys the answer-noise stream apart from every other stream of the run seed.
constexpr uint64_t kAnswerNoiseStream = 0x616e73776e6f6973;  // "answnois"

// metrics.csv columns: step is 1-based; val_loss empty between validations; the time
// columns differ between a resumed and an uninterrupted run, the others do not.
// The generation check's columns (FinetuneJob::check) follow, empty between checks.
const std::vector<std::string> kCheckColumns = {"val_reproduced", "val_gap_closed", "val_r_precision_top3"};
const std::vector<std::string> kMetricColumns = [] {
  std::vector<std::string> c = {"step",         "loss",      "val_loss", "lr",         "grad_norm",
                                "tokens_per_s", "elapsed_s", "step_s",   "allreduce_s"};
  c.insert(c.end(), kCheckColumns.begin(), kCheckColumns.end());
  return c;
}();

// The settings that decide the result: the stage's text plus the world size (dropout
// streams are per rank).
std::string run_fingerprint(const FinetuneJob& job, int world_size) {
  return job.fingerprint + "world_size: " + std::to_string(world_size) + "\n";
}

LrSchedule schedule_of(const FinetuneOptions& o) {
  LrSchedule s;
  s.lr = o.lr;
  s.min_lr = o.min_lr;
  s.warmup_steps = o.warmup_steps;
  s.total_steps = o.steps;
  s.decay = parse_decay(o.schedule, "finetune.schedule");
  return s;
}

class Trainer {
 public:
  Trainer(const FinetuneJob& job, Communicator& comm, FinetuneInputs& in);
  // Loads the checkpoint chosen by options.resume, if any (collective).
  void resume();
  FinetuneResult run();

 private:
  StepOutcome train_step(int64_t step);
  void apply_update(int64_t step, StepOutcome& out);
  std::optional<double> validate();
  // Keeps the adapter in <output>/best_adapter when `values` improves options.best_metric.
  void keep_if_best(const std::map<std::string, double>& values);
  void log_progress(const StepOutcome& s, const std::optional<double>& val, int64_t first_step,
                    Clock::time_point start) const;
  void save();

  const FinetuneJob& job_;
  const FinetuneOptions& o_;
  Communicator& comm_;
  FinetuneInputs& in_;
  LlamaModel& model_;
  const InstructionSplit& train_;
  std::vector<std::pair<std::string, torch::Tensor>> lora_;  // the trainable tensors (PEFT names)
  FlatGradients grads_;
  EpochSampler sampler_;
  AdamW adam_;
  LrSchedule schedule_;
  torch::Device device_;
  LossOn loss_on_;
  AnswerTraining answers_;
  CheckpointStore store_;
  std::vector<float> sync_;    // (n + kExtras) gradient sync buffer, allocated once
  std::string fingerprint_;
  TrainerState state_;
  bool resumed_ = false;
  std::string last_checkpoint_;
};

std::vector<int64_t> split_lengths(const InstructionSplit& s) {
  std::vector<int64_t> len(size_t(s.examples()));
  for (int64_t i = 0; i < s.examples(); ++i) len[size_t(i)] = s.length(i);
  return len;
}

SamplerOptions sampler_options(const FinetuneJob& job, const Communicator& comm) {
  SamplerOptions s;
  s.seed = uint64_t(job.seed);
  s.global_batch = job.options.global_batch;
  s.micro_batch = job.options.micro_batch;
  s.world_size = comm.size();
  s.rank = comm.rank();
  s.group_by_length = job.options.group_by_length;
  return s;
}

Trainer::Trainer(const FinetuneJob& job, Communicator& comm, FinetuneInputs& in)
    : job_(job), o_(job.options), comm_(comm), in_(in), model_(*in.llama.model),
      train_(in.data.splits.at(job.options.train_split)),
      lora_(in.llama.model->lora_parameters()), grads_(lora_),
      sampler_(split_lengths(train_), sampler_options(job, comm)),
      adam_(lora_, {o_.beta1, o_.beta2, o_.eps, o_.weight_decay}),
      schedule_(schedule_of(o_)),
      device_(in.llama.model->device()), loss_on_(o_.loss_on == "all" ? LossOn::All : LossOn::Response),
      answers_(in.answers),
      store_(checkpoints_dir(job.output_dir), o_.keep_last),
      sync_(grads_.size() + kExtras), fingerprint_(run_fingerprint(job, comm.size())) {
  state_.recipe = kRecipe;
  state_.world_size = comm.size();
  state_.fingerprint = fingerprint_;
}

void Trainer::resume() {
  std::optional<std::string> dir = choose_checkpoint(parse_resume_policy(o_.resume, "finetune.resume"), store_,
                                                     "finetune.resume", comm_);
  if (!dir) return;
  const std::string state_path = *dir + "/trainer_state.json";
  const TrainerState saved = TrainerState::from_json(read_file(state_path), state_path);
  check_resumable(saved, kRecipe, fingerprint_, o_.allow_resume_mismatch, *dir, "finetune.resume");
  const auto meta = load_tensors(*dir + "/adapter.safetensors", lora_);
  if (metadata_int(meta, "step", *dir + "/adapter.safetensors") != saved.step)
    throw bad_input("adapter step differs from trainer_state.json").file(*dir + "/adapter.safetensors");
  adam_.load(*dir + "/optimizer.safetensors");
  state_.step = saved.step;
  state_.elapsed_s = saved.elapsed_s;
  state_.items_seen = saved.items_seen;
  state_.last = saved.last;
  resumed_ = true;
  last_checkpoint_ = *dir;
  spdlog::info("finetune: resumed from {} at step {} of {}", *dir, state_.step, o_.steps);
}

StepOutcome Trainer::train_step(int64_t step) {
  // Dropout masks are a pure function of (seed, rank, step): resume replays them.
  torch::manual_seed(step_seed(job_.seed, comm_.rank(), step));
  model_.train(true);
  double loss_sum = 0;
  int64_t loss_tokens = 0, real_tokens = 0;
  answers_.seed = seed_for(uint64_t(job_.seed), {kAnswerNoiseStream, uint64_t(step)});
  for (const auto& examples : sampler_.rank_micro_batches(step)) {
    MicroBatch mb = make_micro_batch(train_, examples, o_.max_seq_len, loss_on_, device_,
                                     &answers_);
    real_tokens += mb.real_tokens;
    if (mb.loss_tokens == 0) continue;
    torch::Tensor loss = summed_token_loss(model_, mb);
    loss.backward();
    loss_sum += loss.item<double>();
    loss_tokens += mb.loss_tokens;
  }
  const size_t n = grads_.size();
  grads_.gather(sync_.data());
  sync_[n + kLossTokens] = float(loss_tokens);
  sync_[n + kLossSum] = float(loss_sum);
  sync_[n + kRealTokens] = float(real_tokens);
  sync_[n + kStopVotes] = stop_requested() ? 1.0f : 0.0f;
  StepOutcome out;
  const auto t0 = Clock::now();
  comm_.allreduce_sum(sync_.data(), sync_.size());
  out.allreduce_s = seconds_since(t0);
  out.real_tokens = int64_t(sync_[n + kRealTokens]);
  out.stop = sync_[n + kStopVotes] > 0.0f;
  apply_update(step, out);
  return out;
}

void Trainer::apply_update(int64_t step, StepOutcome& out) {
  const size_t n = grads_.size();
  const float tokens = sync_[n + kLossTokens];
  if (!(tokens > 0.0f))
    throw bad_input("optimizer step " + std::to_string(step) + " has no loss tokens")
        .field("finetune.max_seq_len")
        .hint("every response of the batch was cut off: raise finetune.max_seq_len");
  out.loss = double(sync_[n + kLossSum]) / double(tokens);
  // Mean over the global batch's loss tokens: W ranks x A micro-steps == 1 x W*A.
  scale(sync_.data(), n, 1.0f / tokens);
  out.grad_norm = l2_norm(sync_.data(), n);
  if (o_.grad_clip > 0 && out.grad_norm > o_.grad_clip)
    scale(sync_.data(), n, float(o_.grad_clip / (out.grad_norm + 1e-6)));
  out.lr = schedule_.at(step);
  grads_.scatter(sync_.data());
  adam_.step(out.lr);
  grads_.zero();
}

std::optional<double> Trainer::validate() {
  const InstructionSplit& val = in_.data.splits.at(o_.val_split);
  const int64_t count = o_.val_examples > 0 ? std::min(o_.val_examples, val.examples()) : val.examples();
  torch::NoGradGuard no_grad;
  model_.eval();
  double sums[2] = {0.0, 0.0};  // loss sum, loss tokens
  std::vector<int64_t> examples;
  for (int64_t i = comm_.rank(); i < count; i += comm_.size()) {
    examples.push_back(i);
    if (int64_t(examples.size()) < o_.micro_batch && i + comm_.size() < count) continue;
    MicroBatch mb = make_micro_batch(val, examples, o_.max_seq_len, loss_on_, device_);
    if (mb.loss_tokens > 0) sums[0] += summed_token_loss(model_, mb).item<double>();
    sums[1] += double(mb.loss_tokens);
    examples.clear();
  }
  comm_.allreduce_sum(sums, 2);
  if (sums[1] == 0) return std::nullopt;
  return sums[0] / sums[1];
}

void Trainer::log_progress(const StepOutcome& s, const std::optional<double>& val, int64_t first_step,
                           Clock::time_point start) const {
  const double session_s = seconds_since(start);
  const double per_step = session_s / double(std::max<int64_t>(1, state_.step - first_step));
  const double eta_s = per_step * double(o_.steps - state_.step);
  spdlog::info("step {}/{} loss {:.4f}{} lr {:.3e} grad_norm {:.3f} | {:.0f} tokens/s | ETA {:.0f} min {:02.0f} s",
               state_.step, o_.steps, s.loss, val ? fmt::format(" val_loss {:.4f}", *val) : "", s.lr,
               s.grad_norm, double(state_.items_seen) / std::max(1e-9, state_.elapsed_s),
               std::floor(eta_s / 60), std::fmod(eta_s, 60.0));
}

void Trainer::keep_if_best(const std::map<std::string, double>& values) {
  auto it = values.find(o_.best_metric);
  if (it == values.end()) return;
  const bool lower_better = o_.best_metric == "val_loss";
  auto best = state_.last.find("best_value");
  if (best != state_.last.end() && (lower_better ? it->second >= best->second : it->second <= best->second)) return;
  state_.last["best_value"] = it->second;
  state_.last["best_step"] = double(state_.step);
  if (!comm_.is_root()) return;
  const std::string dir = job_.output_dir + "/best_adapter", partial = dir + ".partial", old = dir + ".old";
  std::error_code ec;
  std::filesystem::remove_all(partial, ec);
  save_peft_adapter(partial, model_, job_.lora, job_.model_dir);
  std::filesystem::remove_all(old, ec);
  if (std::filesystem::exists(dir)) std::filesystem::rename(dir, old);
  std::filesystem::rename(partial, dir);
  std::filesystem::remove_all(old, ec);
  spdlog::info("finetune: best {} {:.4g} at step {} -> {}", o_.best_metric, it->second, state_.step, dir);
}

void Trainer::save() {
  state_.epoch = sampler_.epoch_of_step(state_.step);
  const auto t0 = Clock::now();
  if (comm_.is_root())
    last_checkpoint_ = store_.save(state_.step, [&](const std::string& dir) {
      save_tensors(dir + "/adapter.safetensors", lora_, {{"step", std::to_string(state_.step)}});
      adam_.save(dir + "/optimizer.safetensors");
      write_file_atomically(dir + "/trainer_state.json", state_.to_json());
    });
  comm_.barrier();  // no rank runs ahead of a checkpoint it might need
  if (comm_.is_root()) spdlog::info("finetune: checkpoint {} ({:.2f} s)", last_checkpoint_, seconds_since(t0));
}

FinetuneResult Trainer::run() {
  const bool root = comm_.is_root();
  std::unique_ptr<MetricsCsv> metrics;
  if (root) {
    metrics = std::make_unique<MetricsCsv>(job_.output_dir + "/metrics.csv", kMetricColumns,
                                           resumed_ ? state_.step : -1);
    spdlog::info("finetune: {} ranks x {} micro-batches of {} = global batch {}; {} LoRA parameters; "
                 "loss on {}; answer noise {}; key list weight {}", comm_.size(), sampler_.accumulation_steps(),
                 o_.micro_batch, o_.global_batch, grads_.size(), o_.loss_on, o_.answer_noise, o_.key_list_weight);
  }
  FinetuneResult result;
  const auto start = Clock::now();
  const double elapsed_before = state_.elapsed_s;
  const int64_t first_step = state_.step;
  while (state_.step < o_.steps) {
    const auto t0 = Clock::now();
    StepOutcome s = train_step(state_.step);
    ++state_.step;
    state_.items_seen += s.real_tokens;
    state_.elapsed_s = elapsed_before + seconds_since(start);
    std::optional<double> val;
    const bool at_end = state_.step == o_.steps;
    if (o_.val_every > 0 && (state_.step % o_.val_every == 0 || at_end)) val = validate();
    std::map<std::string, double> checked;
    if (val) checked["val_loss"] = *val;
    if (job_.check && o_.eval_every > 0 && (state_.step % o_.eval_every == 0 || at_end)) {
      // Rank 0 generates; every rank takes its values, so the best-adapter bookkeeping in
      // state_.last is the same on all ranks.
      std::vector<double> values(kCheckColumns.size(), std::nan(""));
      if (root) {
        const auto found = job_.check(in_.llama.model);
        for (size_t i = 0; i < kCheckColumns.size(); ++i)
          if (auto it = found.find(kCheckColumns[i]); it != found.end()) values[i] = it->second;
      }
      comm_.broadcast(values.data(), values.size() * sizeof(double), 0);
      for (size_t i = 0; i < kCheckColumns.size(); ++i)
        if (!std::isnan(values[i])) checked[kCheckColumns[i]] = values[i];
    }
    const double step_s = seconds_since(t0);
    state_.last["loss"] = s.loss;
    for (const auto& [k, v] : checked) state_.last[k] = v;
    keep_if_best(checked);
    if (root) {
      std::vector<std::optional<double>> row = {double(state_.step), s.loss,      val,     s.lr,
                                                s.grad_norm,         double(s.real_tokens) / step_s,
                                                state_.elapsed_s,    step_s,      s.allreduce_s};
      for (const auto& c : kCheckColumns) {
        auto it = checked.find(c);
        row.push_back(it == checked.end() ? std::nullopt : std::optional<double>(it->second));
      }
      metrics->append(row);
      if (state_.step % o_.log_every == 0 || at_end || val) log_progress(s, val, first_step, start);
      if (checked.size() > (val ? 1u : 0u))
        spdlog::info("step {}: condition reproduced {:.1f}%, gap closed {:.1f}%{}", state_.step,
                     100 * checked["val_reproduced"], 100 * checked["val_gap_closed"],
                     checked.count("val_r_precision_top3")
                         ? fmt::format(", text-only R-Precision top-3 {:.3f}", checked["val_r_precision_top3"])
                         : "");
    }
    if (at_end || s.stop || (o_.checkpoint_every > 0 && state_.step % o_.checkpoint_every == 0)) save();
    if (s.stop && !at_end) {
      if (root) spdlog::warn("finetune: stop requested (signal); checkpoint saved at step {}", state_.step);
      result.stopped_by_signal = true;
      break;
    }
  }
  result.steps_done = state_.step;
  result.last_checkpoint = last_checkpoint_;
  result.last = state_.last;
  if (state_.last.count("best_step")) result.best_adapter_dir = job_.output_dir + "/best_adapter";
  return result;
}

}  // namespace

FinetuneResult run_finetune(const FinetuneJob& job, Communicator& comm) {
  install_stop_handlers();
  set_compute_threads(threads_per_process(job.threads, comm.local_size()));
  FinetuneJob local = job;
  if (job.device == "cuda") local.device = "cuda:" + std::to_string(comm.local_rank());
  FinetuneInputs in;
  run_agreed(comm, [&] { in = load_finetune_inputs(local, comm.size()); });
  if (comm.is_root()) {
    make_dirs(job.output_dir);
    write_file_atomically(job.output_dir + "/config.yaml", job.config_yaml);
  }
  std::unique_ptr<Trainer> trainer;
  run_agreed(comm, [&] {
    trainer = std::make_unique<Trainer>(local, comm, in);
    trainer->resume();
  });
  try {
    FinetuneResult r = trainer->run();
    if (!r.stopped_by_signal && comm.is_root()) {
      r.adapter_dir = job.output_dir + "/adapter";
      save_peft_adapter(r.adapter_dir, *in.llama.model, job.lora, job.model_dir);
      spdlog::info("finetune: {} steps done; adapter (PEFT layout) in {}", r.steps_done, r.adapter_dir);
    }
    comm.barrier();
    return r;
  } catch (const std::exception& e) {
    end_job_on_error(comm, e);  // past setup, an error may be this rank's alone
    throw;
  }
}

}  // namespace mg
