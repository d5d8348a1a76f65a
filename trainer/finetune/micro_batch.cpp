#include "trainer/finetune/micro_batch.h"

#include <algorithm>

#include "core/error.h"
#include "core/random.h"
#include "dataprep/tokenizer/tokenizer.h"
#include "trainer/llama/llama_model.h"

namespace mg {

AnswerTraining answer_training(const std::string& tokenizer_path, double noise, int64_t key_list_weight,
                               bool clean_run_keys) {
  const Tokenizer tokenizer(tokenizer_path);
  const auto digits = [](const std::string& p, size_t from) {
    return p.size() > from && std::all_of(p.begin() + long(from), p.end(), [](char c) { return c >= '0' && c <= '9'; });
  };
  AnswerTraining a;
  a.noise = noise;
  a.key_list_weight = key_list_weight;
  a.clean_run_keys = clean_run_keys;
  a.forms.resize(2);
  for (int id = 0; id < tokenizer.vocab_size(); ++id) {
    const std::string p = tokenizer.piece(id);
    if (digits(p, 0)) a.forms[0].push_back(id);
    else if (!p.empty() && p[0] == ',' && digits(p, 1)) a.forms[1].push_back(id);
    else if (p == ";") a.list_end = id;
  }
  if (noise > 0 && a.forms[0].empty())
    throw bad_input("has no piece made only of digits: answer noise has no code tokens to draw")
        .file(tokenizer_path).field("finetune.answer_noise");
  if (a.forms[1].empty()) a.forms.pop_back();
  return a;
}

namespace {

// Noise and key-list weights on row b (example i, its first L tokens src).
void shape_answer(MicroBatch& mb, torch::TensorAccessor<int64_t, 1> tok, const AnswerTraining& a, const int32_t* src,
                  int64_t L, int64_t answer, int64_t row_start, uint64_t example) {
  // The key list: the answer's tokens before its first ';' (none: no list).
  int64_t list_end = answer;
  if (a.list_end >= 0) {
    const int32_t* end = std::find(src + answer, src + L, int32_t(a.list_end));
    if (end != src + L) list_end = end - src;
  }
  if (a.noise > 0) {
    SplitMix64 rng(a.seed, {example});
    bool run_key = false;  // inside the digits that open a later run (clean_run_keys)
    for (int64_t t = list_end; t + 1 < L; ++t) {
      if (a.clean_run_keys) {
        if (src[t] == a.list_end) {
          run_key = t > list_end;
          continue;
        }
        if (run_key && std::binary_search(a.forms[0].begin(), a.forms[0].end(), int64_t(src[t]))) continue;
        run_key = false;
      }
      for (const std::vector<int64_t>& form : a.forms)
        if (std::binary_search(form.begin(), form.end(), int64_t(src[t]))) {
          if (rng.uniform(0, 1) < a.noise) tok[t] = form[size_t(rng.below(form.size()))];
          break;
        }
    }
  }
  if (list_end > answer)  // the list's targets, its ';' included
    for (int64_t t = answer; t <= list_end; ++t)
      for (int64_t k = 1; k < a.key_list_weight; ++k) {
        mb.repeated.push_back(row_start + t - 1);
        ++mb.loss_tokens;
      }
}

}  // namespace

MicroBatch make_micro_batch(const InstructionSplit& split, const std::vector<int64_t>& examples,
                            int64_t max_len, LossOn loss_on, const torch::Device& device,
                            const AnswerTraining* answers) {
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
    const int64_t answer = std::max<int64_t>(1, split.prompt_len[size_t(i)]);
    // Token t is in the loss from `first` on; it is predicted at position t - 1.
    const int64_t first = loss_on == LossOn::All ? 1 : answer;
    for (int64_t t = 0; t < L; ++t) tok[b][t] = src[t];
    for (int64_t t = first; t < L; ++t) {
      tgt[b][t - 1] = src[t];
      ++mb.loss_tokens;
    }
    // A caption (m2t) is text, not codes: neither noised nor weighted.
    if (answers && !task_answers_text(TaskKind(split.task[size_t(i)])))
      shape_answer(mb, tok[b], *answers, src, L, answer, b * T, uint64_t(i));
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
  if (!batch.repeated.empty())
    rows = torch::cat({rows, torch::tensor(batch.repeated, torch::kInt64).to(rows.device())});
  return model.token_loss(hidden.reshape({-1, H}).index_select(0, rows), flat_targets.index_select(0, rows));
}

}  // namespace mg
