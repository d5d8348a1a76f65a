#include "trainer/generate/token_generator.h"

#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>

#include "core/error.h"
#include "trainer/llama/llama_model.h"

namespace mg {
namespace {

// (B, T) right-padded int64 batch of `rows`.
torch::Tensor pad_rows(const std::vector<std::vector<int64_t>>& rows, int64_t width) {
  auto t = torch::zeros({int64_t(rows.size()), width}, torch::kLong);
  auto a = t.accessor<int64_t, 2>();
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < rows[i].size(); ++j) a[int64_t(i)][int64_t(j)] = rows[i][j];
  return t;
}

// Logits (B, V) of the last real token of every row.
torch::Tensor last_logits(const torch::Tensor& logits, const std::vector<int64_t>& lengths) {
  auto idx = torch::tensor(lengths, torch::kLong).sub(1).to(logits.device());
  auto rows = torch::arange(logits.size(0), torch::TensorOptions(torch::kLong).device(logits.device()));
  return logits.index({rows, idx}).to(torch::kCPU, torch::kFloat32);
}

torch::Tensor allowed_mask(const CodeGrammar& g, const std::vector<CodeGrammar::State>& states,
                           int64_t vocab) {
  auto mask = torch::zeros({int64_t(states.size()), vocab}, torch::kBool);
  auto m = mask.accessor<bool, 2>();
  for (size_t i = 0; i < states.size(); ++i) {
    // A finished row allows nothing; its draw is discarded, but an all-masked row would
    // give the sampler NaN probabilities (multinomial throws), so it allows everything.
    if (states[i].done) {
      mask[int64_t(i)].fill_(true);
      continue;
    }
    for (int64_t id : g.allowed(states[i]))
      if (id < vocab) m[int64_t(i)][id] = true;
  }
  return mask;
}

}  // namespace

std::vector<GeneratedTokens> generate_tokens(LlamaModel& model,
                                             const std::vector<std::vector<int64_t>>& prompts,
                                             const std::vector<uint64_t>& seeds,
                                             const TokenGenerationOptions& opt,
                                             const CodeGrammar* grammar) {
  const int64_t b = int64_t(prompts.size());
  if (b == 0) return {};
  if (seeds.size() != prompts.size()) throw internal_error("generate_tokens: one seed per prompt");
  torch::NoGradGuard no_grad;
  std::vector<at::Generator> gens;
  for (uint64_t s : seeds) gens.push_back(at::make_generator<at::CPUGeneratorImpl>(s));
  std::vector<std::vector<int64_t>> seqs = prompts;
  std::vector<int64_t> lengths;
  int64_t longest = 0;
  for (const auto& p : prompts) {
    if (p.empty()) throw bad_input("empty prompt");
    lengths.push_back(int64_t(p.size()));
    longest = std::max<int64_t>(longest, int64_t(p.size()));
  }
  const auto dev = model.device();
  KvCache cache;
  torch::Tensor logits;
  if (opt.use_cache) {
    cache = model.new_cache(b, longest + opt.max_new_tokens);
    logits = last_logits(model.forward_cached(pad_rows(seqs, longest).to(dev), cache,
                                              torch::tensor(lengths, torch::kLong).to(dev)), lengths);
  } else {
    logits = last_logits(model.forward(pad_rows(seqs, longest).to(dev),
                                       torch::tensor(lengths, torch::kLong).to(dev)), lengths);
  }
  const int64_t vocab = logits.size(1);
  std::vector<GeneratedTokens> out(static_cast<size_t>(b));
  std::vector<CodeGrammar::State> states(static_cast<size_t>(b));
  std::vector<bool> active(static_cast<size_t>(b), true);
  for (int64_t step = 0; step < opt.max_new_tokens; ++step) {
    // A finished row is fed nothing: its logits are undefined (NaN with no new key);
    // give it a neutral row so sampling stays valid. Its draw is discarded.
    for (int64_t i = 0; i < b; ++i)
      if (!active[size_t(i)]) logits[i].zero_();
    auto mask = grammar ? allowed_mask(*grammar, states, vocab) : torch::Tensor();
    auto next = sample_next(logits, mask, opt.sampling, gens);
    std::vector<int64_t> counts(static_cast<size_t>(b), 0);
    bool any = false;
    for (int64_t i = 0; i < b; ++i) {
      if (!active[size_t(i)]) continue;
      const int64_t tok = next[i].item<int64_t>();
      if (grammar && !grammar->advance(states[size_t(i)], tok)) throw internal_error("grammar rejected a sampled token");
      if (tok == opt.eos_id) { out[size_t(i)].ended = true; active[size_t(i)] = false; continue; }
      out[size_t(i)].tokens.push_back(tok);
      seqs[size_t(i)].push_back(tok);
      lengths[size_t(i)] += 1;
      counts[size_t(i)] = 1;
      any = true;
    }
    if (!any || step + 1 == opt.max_new_tokens) break;
    if (opt.use_cache) {
      auto feed = torch::zeros({b, 1}, torch::kLong);
      for (int64_t i = 0; i < b; ++i) feed[i][0] = seqs[size_t(i)].back();
      logits = model.forward_cached(feed.to(dev), cache, torch::tensor(counts, torch::kLong).to(dev))
                   .select(1, 0).to(torch::kCPU, torch::kFloat32);
    } else {
      int64_t w = *std::max_element(lengths.begin(), lengths.end());
      logits = last_logits(model.forward(pad_rows(seqs, w).to(dev), torch::tensor(lengths, torch::kLong).to(dev)),
                           lengths);
    }
  }
  return out;
}

}  // namespace mg
