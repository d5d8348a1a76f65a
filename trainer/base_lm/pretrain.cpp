#include "trainer/base_lm/pretrain.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <numeric>
#include <optional>

#include "core/progress.h"
#include "trainer/distributed/communicator.h"
#include "trainer/finetune/micro_batch.h"
#include "trainer/llama/llama_model.h"
#include "trainer/training/adamw.h"
#include "trainer/training/flat_gradients.h"
#include "trainer/training/lr_schedule.h"

namespace mg {

double copy_accuracy(LlamaModel& model, const PretrainCorpus& corpus, const Tokenizer& tokenizer,
                     int documents) {
  torch::NoGradGuard no_grad;
  const bool was_training = model.is_training();
  model.train(false);
  int64_t right = 0, total = 0;
  for (int d = 0; d < documents; ++d) {
    const std::string doc = corpus.held_out_copy(d);
    // The second copy starts where the first one and its line break end.
    const size_t first = tokenizer.encode(doc.substr(0, doc.find('\n') + 1)).size() + 1;
    std::vector<int64_t> ids = {tokenizer.bos_id()};
    for (int t : tokenizer.encode(doc)) ids.push_back(t);
    const torch::Tensor input = torch::tensor(ids, torch::kInt64).unsqueeze(0).to(model.device());
    const torch::Tensor predicted = model.forward(input).argmax(-1).squeeze(0).cpu();
    const int64_t* p = predicted.data_ptr<int64_t>();
    for (size_t i = std::max<size_t>(first, 1); i < ids.size(); ++i) {
      // Codes only ("40", or ",40" with code-and-comma pieces), not the separators.
      std::string piece = tokenizer.piece(int(ids[i]));
      if (!piece.empty() && piece[0] == ',') piece.erase(0, 1);
      if (piece.empty() || piece.find_first_not_of("0123456789") != std::string::npos) continue;
      right += p[i - 1] == ids[i];
      ++total;
    }
  }
  model.train(was_training);
  return total ? double(right) / double(total) : 0.0;
}

PretrainReport pretrain_base(LlamaModel& model, const PretrainCorpus& corpus, const Tokenizer& tokenizer,
                             const BaseLmOptions& o, Communicator& comm) {
  model.set_base_trainable(true);
  model.train(true);
  AdamW adam(model.base_parameters(), {0.9, 0.95, 1e-8, 0.01});
  LrSchedule schedule;
  schedule.lr = o.pretrain_lr;
  schedule.min_lr = o.pretrain_lr / 10;
  schedule.warmup_steps = o.pretrain_warmup;
  schedule.total_steps = o.pretrain_steps;
  schedule.decay = LrSchedule::Decay::Cosine;
  // With several ranks, one allreduce per step sums [the gradients | the loss sum].
  std::optional<FlatGradients> grads;
  std::vector<float> sync;
  if (comm.size() > 1) {
    grads.emplace(adam.params());
    sync.resize(grads->size() + 1);
  }
  PretrainReport r;
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<Progress> progress;
  if (comm.is_root()) progress.emplace("base-lm pretrain", o.pretrain_steps, "steps");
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
    // Micro-batches of documents of similar length pad little; the step's loss is the
    // same sum over its tokens whatever the grouping. They are dealt to the ranks in snake
    // order (0, 1, .., W-1, W-1, .., 0, ...), so that the longest do not all go to one.
    std::vector<int64_t> order(size_t(o.pretrain_batch));
    std::iota(order.begin(), order.end(), int64_t(0));
    std::stable_sort(order.begin(), order.end(), [&](int64_t a, int64_t b) { return docs.length(a) < docs.length(b); });
    double loss_sum = 0;
    for (int b = 0, k = 0; b < o.pretrain_batch; b += o.pretrain_micro_batch, ++k) {
      const int lap = k / comm.size(), seat = k % comm.size();
      if ((lap % 2 == 0 ? seat : comm.size() - 1 - seat) != comm.rank()) continue;
      const std::vector<int64_t> idx(order.begin() + b, order.begin() + std::min(o.pretrain_batch, b + o.pretrain_micro_batch));
      const MicroBatch mb = make_micro_batch(docs, idx, o.pretrain_max_len, LossOn::All, model.device());
      torch::Tensor loss = summed_token_loss(model, mb);
      (loss / double(loss_tokens)).backward();
      loss_sum += loss.item<double>();
      ++r.micro_batches;
    }
    if (grads) {
      grads->gather(sync.data());
      sync.back() = float(loss_sum);
      comm.allreduce_sum(sync.data(), sync.size());
      grads->scatter(sync.data());
      loss_sum = sync.back();
    }
    {
      torch::NoGradGuard no_grad;
      std::vector<torch::Tensor> g;
      for (auto& [name, p] : adam.params()) g.push_back(p.grad());
      torch::nn::utils::clip_grad_norm_(g, 1.0);
    }
    adam.step(schedule.at(step));
    adam.zero_grad();
    const double loss = loss_sum / double(loss_tokens);
    if (step == 0) r.first_loss = loss;
    r.last_loss = loss;
    if (!progress) continue;
    progress->advance(1);
    progress->set_status(fmt::format("loss {:.4f}", loss));
    // Copying forms abruptly (a phase change), so it is logged along the way; the
    // caller measures the finished base.
    if ((step + 1) % std::max<int64_t>(1, o.pretrain_steps / 10) == 0 && step + 1 < o.pretrain_steps)
      spdlog::info("base-lm pretrain: step {}, copies {:.1f}% of held-out random codes", step + 1,
                   100 * copy_accuracy(model, corpus, tokenizer, 16));
  }
  if (progress) progress->finish();
  model.set_base_trainable(false);
  model.train(false);
  r.steps = o.pretrain_steps;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace mg
