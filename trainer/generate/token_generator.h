#pragma once
// Batched autoregressive generation with the KV cache: prompts are prefilled together
// (right padded, per-row lengths), then each step feeds one token per unfinished row.
// With a CodeGrammar the sampler only sees tokens that keep the answer a valid code
// list. `use_cache = false` re-runs the whole prefix every step (the reference's way;
// kept as the benchmark baseline).
#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "trainer/generate/code_grammar.h"
#include "trainer/generate/sampler.h"

namespace mg {

class LlamaModel;

struct TokenGenerationOptions {
  SamplingOptions sampling;
  int64_t max_new_tokens = 200;
  bool use_cache = true;
  int64_t eos_id = 2;
};

struct GeneratedTokens {
  std::vector<int64_t> tokens;  // the answer, EOS excluded
  bool ended = false;           // EOS was produced within max_new_tokens
};

// One seed per prompt: a prompt's answer does not depend on what it is batched with.
std::vector<GeneratedTokens> generate_tokens(LlamaModel& model,
                                             const std::vector<std::vector<int64_t>>& prompts,
                                             const std::vector<uint64_t>& seeds,
                                             const TokenGenerationOptions& opt,
                                             const CodeGrammar* grammar);

}  // namespace mg
