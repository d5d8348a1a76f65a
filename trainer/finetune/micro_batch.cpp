#include "trainer/finetune/micro_batch.h"

#include <algorithm>

#include "core/error.h"
#include "core/random.h"
#include "dataprep/tokenizer/tokenizer.h"
#include "trainer/llama/llama_model.h"

namespace mg {

std::vector<int64_t> code_token_ids(const std::string& tokenizer_path) {
  const Tokenizer tokenizer(tokenizer_path);
  std::vector<int64_t> ids;
  for (int id = 0; id < tokenizer.vocab_size(); ++id) {
    const std::string p = tokenizer.piece(id);
    if (!p.empty() && std::all_of(p.begin(), p.end(), [](char c) { return c >= '0' && c <= '9'; })) ids.push_back(id);
  }
  if (ids.empty())
    throw bad_input("has no piece made only of digits: answer noise has no code tokens to draw")
        .file(tokenizer_path).field("finetune.answer_noise");
  return ids;
}

MicroBatch make_micro_batch(const InstructionSplit& split, const std::vector<int64_t>& examples,
                            int64_t max_len, LossOn loss_on, const torch::Device& device,
                            const AnswerNoise* noise) {
  const int64_t B = int64_t(examples.size());
  std::vector<int64_t> len(examples.size());
  int64_t T = 1;
  for (int64_t b = 0; b < B; ++b) {
    len[size_t(b)] = std::min<int64_t>(split.length(examples[size_t(b)]), max_len);
    T = std::max(T, len[size_t(b)]);
  }
  MicroBatch mb;
  torch::Tensor tokens = torch::zeros({B, T}, torch::kInt64);
  torch::Tensor targets = torch::full({B, T}, -1, torch::kInt64);
  auto tok = tokens.accessor<int64_t, 2>();
  auto tgt = targets.accessor<int64_t, 2>();
  for (int64_t b = 0; b < B; ++b) {
    const int64_t i = examples[size_t(b)], L = len[size_t(b)];
    const int32_t* src = split.tokens.data() + split.offsets[size_t(i)];
    // Token t is in the loss from `first` on; it is predicted at position t - 1.
    const int64_t first = loss_on == LossOn::All ? 1 : std::max<int64_t>(1, split.prompt_len[size_t(i)]);
    for (int64_t t = 0; t < L; ++t) tok[b][t] = src[t];
    if (noise && noise->share > 0) {
      SplitMix64 rng(noise->seed, {uint64_t(i)});
      const auto& codes = noise->code_tokens;
      for (int64_t t = std::max<int64_t>(1, split.prompt_len[size_t(i)]); t + 1 < L; ++t)
        if (std::binary_search(codes.begin(), codes.end(), int64_t(src[t])) && rng.uniform(0, 1) < noise->share)
          tok[b][t] = codes[size_t(rng.below(codes.size()))];
    }
    for (int64_t t = first; t < L; ++t) {
      tgt[b][t - 1] = src[t];
      ++mb.loss_tokens;
    }
    mb.real_tokens += L;
  }
  mb.tokens = tokens.to(device);
  mb.targets = targets.to(device);
  mb.lengths = torch::tensor(len, torch::kInt64).to(device);
  return mb;
}

torch::Tensor summed_token_loss(LlamaModel& model, const MicroBatch& batch) {
  torch::Tensor hidden = model.forward_hidden(batch.tokens, batch.lengths);  // (B,T,H)
  const int64_t H = hidden.size(-1);
  torch::Tensor flat_targets = batch.targets.reshape({-1});                 // (B*T)
  torch::Tensor rows = flat_targets.ne(-1).nonzero().squeeze(1);            // (N)
  return model.token_loss(hidden.reshape({-1, H}).index_select(0, rows), flat_targets.index_select(0, rows));
}

}  // namespace mg
