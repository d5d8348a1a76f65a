// run_lm_check: full forward for the logits, then greedy decoding with the KV cache.
#include <spdlog/spdlog.h>

#include "core/error.h"
#include "dataprep/npy/npy.h"
#include "trainer/llama/llama_model.h"
#include "trainer/llama/lm_check.h"

namespace mg {
namespace {

std::vector<int64_t> greedy(LlamaModel& model, const std::vector<int64_t>& prompt, int64_t n, int64_t eos) {
  std::vector<int64_t> out;
  if (n <= 0) return out;
  const int64_t T = int64_t(prompt.size());
  KvCache cache = model.new_cache(1, T + n);
  torch::Tensor logits = model.forward_cached(torch::tensor(prompt, torch::kInt64).view({1, T}), cache);
  int64_t next = logits[0][T - 1].argmax().item<int64_t>();
  for (int64_t i = 0; i < n; ++i) {
    out.push_back(next);
    if (next == eos || i + 1 == n) break;
    logits = model.forward_cached(torch::full({1, 1}, next, torch::kInt64), cache);
    next = logits[0][0].argmax().item<int64_t>();
  }
  return out;
}

}  // namespace

LmCheckResult run_lm_check(const LmCheckRequest& rq) {
  if (rq.ids.empty()) throw bad_input("no prompt token ids").field("--ids");
  LoraOptions lora;
  lora.init_adapter = rq.adapter_dir;
  LoadedLlama llama = load_llama(rq.model.dir, rq.model, rq.adapter_dir.empty() ? nullptr : &lora, rq.device);
  LlamaModel& model = *llama.model;
  model.eval();
  torch::NoGradGuard no_grad;

  LmCheckResult r;
  r.vocab_size = llama.config.vocab_size;
  r.prompt_ids = rq.ids;
  for (int64_t id : r.prompt_ids)
    if (id < 0 || id >= r.vocab_size)
      throw bad_input("token id " + std::to_string(id) + " outside the vocabulary [0, " + std::to_string(r.vocab_size) + ")")
          .field("--ids");
  const int64_t T = int64_t(r.prompt_ids.size());
  torch::Tensor logits = model.forward(torch::tensor(r.prompt_ids, torch::kInt64).view({1, T}))[0].contiguous().cpu();
  write_npy_f32(rq.out_npy, logits.data_ptr<float>(), {T, r.vocab_size});
  r.continuation = greedy(model, r.prompt_ids, rq.greedy_tokens, llama.config.eos_token_id);
  return r;
}

}  // namespace mg
