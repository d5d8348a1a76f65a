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
    if (CodeGrammar::free_text(states[i])) {  // a caption: all but BOS
      mask[int64_t(i)].fill_(true);
      if (g.bos_id() < vocab) m[int64_t(i)][g.bos_id()] = false;
      continue;
    }
    for (int64_t id : g.allowed(states[i]))
      if (id < vocab) m[int64_t(i)][id] = true;
  }
  return mask;
}

// The batch being decoded: which prompt each slot holds, its text so far, its grammar
// state, and the KV cache whose row i belongs to slot i.
class Batch {
 public:
  Batch(LlamaModel& model, const std::vector<std::vector<int64_t>>& prompts, const TokenGenerationOptions& opt,
        int64_t slots, int64_t capacity)
      : model_(model), prompts_(prompts), opt_(opt), dev_(model.device()), row_(size_t(slots), -1),
        seqs_(size_t(slots)), states_(size_t(slots)), produced_(size_t(slots), 0) {
    if (opt.use_cache) cache_ = model.new_cache(slots, capacity);
    for (auto& s : states_) s.done = true;
  }

  int64_t slots() const { return int64_t(row_.size()); }
  int64_t prompt_of(int64_t i) const { return row_[size_t(i)]; }
  bool empty() const {
    return std::all_of(row_.begin(), row_.end(), [](int64_t r) { return r < 0; });
  }
  std::vector<CodeGrammar::State>& states() { return states_; }
  int64_t copied_prefills() const { return copied_prefills_; }

  // Puts prompts[p] into slot i for each (i, p), and computes their next-token logits:
  // all slots at once in one batched prefill, or each new one alone (its cache row only).
  void admit(const std::vector<std::pair<int64_t, int64_t>>& entries) {
    for (auto [i, p] : entries) {
      row_[size_t(i)] = p;
      seqs_[size_t(i)] = prompts_[size_t(p)];
      states_[size_t(i)] = opt_.grammar_start_of.empty() ? CodeGrammar::State{} : opt_.grammar_start_of[size_t(p)];
      produced_[size_t(i)] = 0;
    }
    if (!opt_.use_cache) return;  // the next step's full forward covers them
    if (int64_t(entries.size()) == slots()) {
      std::vector<int64_t> lengths;
      int64_t width = 0;
      for (const auto& s : seqs_) lengths.push_back(int64_t(s.size())), width = std::max(width, int64_t(s.size()));
      cache_.lengths.zero_();
      logits_ = last_logits(model_.forward_cached(pad_rows(seqs_, width).to(dev_), cache_,
                                                  torch::tensor(lengths, torch::kLong).to(dev_)),
                            lengths);
      return;
    }
    for (auto [i, p] : entries) {
      const int64_t len = int64_t(seqs_[size_t(i)].size());
      cache_.lengths[i] = len;
      if (seqs_[size_t(i)] == last_prefill_.tokens) {  // a key candidate's or MultiModality's twin
        for (size_t l = 0; l < cache_.k.size(); ++l) {
          cache_.k[l][i].narrow(1, 0, len).copy_(last_prefill_.k[l]);
          cache_.v[l][i].narrow(1, 0, len).copy_(last_prefill_.v[l]);
        }
        logits_[i].copy_(last_prefill_.logits);
        ++copied_prefills_;
        continue;
      }
      // The slot's cache row as a batch of one (views: the writes land in the batch's
      // cache); positions restart at 0, so the old answer's entries are overwritten or
      // masked.
      KvCache row;
      for (size_t l = 0; l < cache_.k.size(); ++l) {
        row.k.push_back(cache_.k[l].narrow(0, i, 1));
        row.v.push_back(cache_.v[l].narrow(0, i, 1));
      }
      row.lengths = torch::zeros({1}, torch::kLong);
      torch::Tensor l = last_logits(model_.forward_cached(pad_rows({seqs_[size_t(i)]}, len).to(dev_), row,
                                                          torch::tensor({len}, torch::kLong).to(dev_)),
                                    {len});
      logits_[i].copy_(l[0]);
      last_prefill_.tokens = seqs_[size_t(i)];
      last_prefill_.k.clear();
      last_prefill_.v.clear();
      for (size_t j = 0; j < cache_.k.size(); ++j) {
        last_prefill_.k.push_back(cache_.k[j][i].narrow(1, 0, len).clone());
        last_prefill_.v.push_back(cache_.v[j][i].narrow(1, 0, len).clone());
      }
      last_prefill_.logits = l[0].clone();
    }
  }

  // Next-token logits (slots, V); rows of empty slots are neutral (their draws are
  // discarded, but must be valid).
  torch::Tensor logits() {
    if (!opt_.use_cache) {
      std::vector<std::vector<int64_t>> rows;
      std::vector<int64_t> lengths;
      int64_t width = 1;
      for (size_t i = 0; i < seqs_.size(); ++i) {
        rows.push_back(row_[i] >= 0 ? seqs_[i] : std::vector<int64_t>{0});
        lengths.push_back(int64_t(rows.back().size()));
        width = std::max(width, lengths.back());
      }
      logits_ = last_logits(model_.forward(pad_rows(rows, width).to(dev_), torch::tensor(lengths, torch::kLong).to(dev_)),
                            lengths);
    }
    for (int64_t i = 0; i < slots(); ++i)
      if (row_[size_t(i)] < 0) logits_[i].zero_();
    return logits_;
  }

  // Appends `tok` to slot i's answer; false when the answer is now at its token limit.
  bool append(int64_t i, int64_t tok) {
    seqs_[size_t(i)].push_back(tok);
    return ++produced_[size_t(i)] < limit(row_[size_t(i)]);
  }
  int64_t limit(int64_t p) const {
    return opt_.max_new_tokens_of.empty() ? opt_.max_new_tokens : opt_.max_new_tokens_of[size_t(p)];
  }
  void release(int64_t i) {
    row_[size_t(i)] = -1;
    states_[size_t(i)].done = true;  // allows every token: an empty row's draw stays valid
  }

  // One decoding step for the slots with fed[i] (their last token); the others keep
  // their cache row as it is.
  void decode(const std::vector<bool>& fed) {
    if (!opt_.use_cache) return;
    const int64_t b = slots();
    auto feed = torch::zeros({b, 1}, torch::kLong);
    std::vector<int64_t> counts(size_t(b), 0);
    for (int64_t i = 0; i < b; ++i)
      if (fed[size_t(i)]) feed[i][0] = seqs_[size_t(i)].back(), counts[size_t(i)] = 1;
    logits_ = model_.forward_cached(feed.to(dev_), cache_, torch::tensor(counts, torch::kLong).to(dev_))
                  .select(1, 0)
                  .to(torch::kCPU, torch::kFloat32);
  }

 private:
  LlamaModel& model_;
  const std::vector<std::vector<int64_t>>& prompts_;
  const TokenGenerationOptions& opt_;
  const torch::Device dev_;
  std::vector<int64_t> row_;                  // prompt index per slot, -1 = empty
  std::vector<std::vector<int64_t>> seqs_;    // prompt + answer so far
  std::vector<CodeGrammar::State> states_;
  std::vector<int64_t> produced_;             // answer tokens so far
  KvCache cache_;
  torch::Tensor logits_;
  // The last prompt prefilled alone, its cache entries and next-token logits: the same
  // prompt admitted next is copied, not computed again (a prefill of one row is a function
  // of its tokens alone, so the copy is what the computation would give, bit for bit).
  struct Prefill {
    std::vector<int64_t> tokens;
    std::vector<torch::Tensor> k, v;  // per layer (kv heads, tokens, head dim)
    torch::Tensor logits;             // (V)
  } last_prefill_;
  int64_t copied_prefills_ = 0;
};

}  // namespace

std::vector<GeneratedTokens> generate_tokens(LlamaModel& model,
                                             const std::vector<std::vector<int64_t>>& prompts,
                                             const std::vector<uint64_t>& seeds,
                                             const TokenGenerationOptions& opt,
                                             const CodeGrammar* grammar, GenerationStats* stats) {
  const int64_t n = int64_t(prompts.size());
  if (n == 0) return {};
  if (seeds.size() != prompts.size()) throw internal_error("generate_tokens: one seed per prompt");
  if (!opt.max_new_tokens_of.empty() && opt.max_new_tokens_of.size() != prompts.size())
    throw internal_error("generate_tokens: max_new_tokens_of needs one limit per prompt");
  if (!opt.temperature_of.empty() && opt.temperature_of.size() != prompts.size())
    throw internal_error("generate_tokens: temperature_of needs one temperature per prompt");
  if (!opt.grammar_start_of.empty() && opt.grammar_start_of.size() != prompts.size())
    throw internal_error("generate_tokens: grammar_start_of needs one state per prompt");
  int64_t capacity = 0;
  for (size_t i = 0; i < prompts.size(); ++i) {
    if (prompts[i].empty()) throw bad_input("empty prompt");
    const int64_t limit = opt.max_new_tokens_of.empty() ? opt.max_new_tokens : opt.max_new_tokens_of[i];
    if (limit < 1) throw bad_input("max_new_tokens must be >= 1").field("generate.max_new_tokens");
    capacity = std::max<int64_t>(capacity, int64_t(prompts[i].size()) + limit);
  }
  torch::NoGradGuard no_grad;
  std::vector<at::Generator> gens;
  for (uint64_t s : seeds) gens.push_back(at::make_generator<at::CPUGeneratorImpl>(s));
  const at::Generator idle = at::make_generator<at::CPUGeneratorImpl>(0);

  const int64_t b = opt.slots > 0 ? std::min(opt.slots, n) : n;
  Batch batch(model, prompts, opt, b, capacity);
  int64_t next = 0;
  // Free slots take the next prompts: at once (continuous), or when all are free (static).
  auto fill = [&] {
    if (!opt.continuous && !batch.empty()) return;
    std::vector<std::pair<int64_t, int64_t>> entries;
    for (int64_t i = 0; i < b && next < n; ++i)
      if (batch.prompt_of(i) < 0) entries.emplace_back(i, next++);
    if (!entries.empty()) batch.admit(entries);
  };
  fill();
  if (stats) *stats = {0, 0, b};

  std::vector<GeneratedTokens> out(static_cast<size_t>(n));
  while (!batch.empty()) {
    torch::Tensor logits = batch.logits();
    auto mask = grammar ? allowed_mask(*grammar, batch.states(), logits.size(1)) : torch::Tensor();
    std::vector<at::Generator> row_gens;
    std::vector<double> row_temperatures;
    for (int64_t i = 0; i < b; ++i) {
      const int64_t p = batch.prompt_of(i);
      row_gens.push_back(p >= 0 ? gens[size_t(p)] : idle);
      if (!opt.temperature_of.empty()) row_temperatures.push_back(p >= 0 ? opt.temperature_of[size_t(p)] : 0.0);
    }
    auto drawn = sample_next(logits, mask, opt.sampling, row_gens, row_temperatures);
    std::vector<bool> fed(size_t(b), false);
    for (int64_t i = 0; i < b; ++i) {
      const int64_t p = batch.prompt_of(i);
      if (p < 0) continue;
      const int64_t tok = drawn[i].item<int64_t>();
      if (grammar && !grammar->advance(batch.states()[size_t(i)], tok))
        throw internal_error("grammar rejected a sampled token");
      if (stats) ++stats->row_steps;
      if (tok == opt.eos_id) {
        out[size_t(p)].ended = true;
        batch.release(i);
        continue;
      }
      out[size_t(p)].tokens.push_back(tok);
      if (batch.append(i, tok)) fed[size_t(i)] = true;
      else batch.release(i);
    }
    if (stats) ++stats->steps;
    if (std::find(fed.begin(), fed.end(), true) != fed.end()) batch.decode(fed);
    fill();
  }
  if (stats) stats->copied_prefills = batch.copied_prefills();
  return out;
}

}  // namespace mg
