#include "trainer/base_lm/pretrain.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "core/progress.h"
#include "trainer/finetune/micro_batch.h"
#include "trainer/llama/llama_model.h"
#include "trainer/training/adamw.h"
#include "trainer/training/lr_schedule.h"

namespace mg {

PretrainReport pretrain_base(LlamaModel& model, const PretrainCorpus& corpus, const Tokenizer& tokenizer,
                             const BaseLmOptions& o) {
  model.set_base_trainable(true);
  model.train(true);
  AdamW adam(model.base_parameters(), {0.9, 0.95, 1e-8, 0.01});
  LrSchedule schedule;
  schedule.lr = o.pretrain_lr;
  schedule.min_lr = o.pretrain_lr / 10;
  schedule.warmup_steps = o.pretrain_warmup;
  schedule.total_steps = o.pretrain_steps;
  schedule.decay = LrSchedule::Decay::Cosine;
  PretrainReport r;
  const auto t0 = std::chrono::steady_clock::now();
  Progress progress("base-lm pretrain", o.pretrain_steps, "steps");
  for (int64_t step = 0; step < o.pretrain_steps; ++step) {
    InstructionSplit docs;
    docs.offsets = {0};
    for (int i = 0; i < o.pretrain_batch; ++i) {
      const std::vector<int32_t> t = corpus.tokens(tokenizer, step * o.pretrain_batch + i, o.pretrain_max_len);
      docs.tokens.insert(docs.tokens.end(), t.begin(), t.end());
      docs.offsets.push_back(int64_t(docs.tokens.size()));
      docs.prompt_len.push_back(1);
    }
    int64_t loss_tokens = 0;
    for (int64_t i = 0; i < docs.examples(); ++i) loss_tokens += docs.length(i) - 1;
    double loss_sum = 0;
    for (int b = 0; b < o.pretrain_batch; b += o.pretrain_micro_batch) {
      std::vector<int64_t> idx;
      for (int i = b; i < std::min(o.pretrain_batch, b + o.pretrain_micro_batch); ++i) idx.push_back(i);
      const MicroBatch mb = make_micro_batch(docs, idx, o.pretrain_max_len, LossOn::All, model.device());
      torch::Tensor loss = summed_token_loss(model, mb);
      (loss / double(loss_tokens)).backward();
      loss_sum += loss.item<double>();
    }
    {
      torch::NoGradGuard no_grad;
      std::vector<torch::Tensor> grads;
      for (auto& [name, p] : adam.params()) grads.push_back(p.grad());
      torch::nn::utils::clip_grad_norm_(grads, 1.0);
    }
    adam.step(schedule.at(step));
    adam.zero_grad();
    const double loss = loss_sum / double(loss_tokens);
    if (step == 0) r.first_loss = loss;
    r.last_loss = loss;
    progress.advance(1);
    progress.set_status(fmt::format("loss {:.4f}", loss));
  }
  progress.finish();
  model.set_base_trainable(false);
  model.train(false);
  r.steps = o.pretrain_steps;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace mg
