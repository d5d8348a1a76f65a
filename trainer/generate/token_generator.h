#pragma once
// Batched autoregressive generation with the KV cache (docs/method.md#batching-answers):
// up to `slots` prompts decode together, one token per row and step. With continuous
// batching, a row that ends (EOS or max_new_tokens) hands its slot and its cache row to
// the next waiting prompt at once, prefilled alone, so a batch never idles on its
// longest answer; `continuous = false` is static batching (the next `slots` prompts start
// only when every row of the batch has ended), kept as the benchmark baseline. With a
// CodeGrammar the sampler only sees tokens that keep the answer a valid code list.
// `use_cache = false` re-runs the whole prefix every step (the reference's way; kept as
// the benchmark baseline).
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
  // Per prompt (as a server's per-request limit), overriding max_new_tokens where given;
  // empty = max_new_tokens for every prompt.
  std::vector<int64_t> max_new_tokens_of;
  // Per prompt, the sampling temperature instead of sampling.temperature (0 = greedy);
  // empty = sampling.temperature for every prompt.
  std::vector<double> temperature_of;
  // Per prompt, the grammar's state at the answer's start (CodeGrammar::start of its
  // layout); empty = the plain code list for every prompt.
  std::vector<CodeGrammar::State> grammar_start_of;
  bool use_cache = true;
  int64_t eos_id = 2;
  int64_t slots = 16;        // rows decoded at once (generate.batch_size); <= 0: all prompts
  bool continuous = true;
};

// What a call did, for benchmarks and tests.
struct GenerationStats {
  int64_t steps = 0;         // decoding steps (one model call each)
  int64_t row_steps = 0;     // rows that drew a token, summed over the steps
  int64_t slots = 0;         // rows of the batch: row_steps / (steps * slots) is its use
  int64_t copied_prefills = 0;  // prompts admitted alone whose prefill was the one before's
};

struct GeneratedTokens {
  std::vector<int64_t> tokens;  // the answer, EOS excluded
  bool ended = false;           // EOS was produced within max_new_tokens
};

// One seed per prompt: a prompt's answer does not depend on what it is batched with,
// nor on when it got a slot. Answers come back in prompt order.
std::vector<GeneratedTokens> generate_tokens(LlamaModel& model,
                                             const std::vector<std::vector<int64_t>>& prompts,
                                             const std::vector<uint64_t>& seeds,
                                             const TokenGenerationOptions& opt,
                                             const CodeGrammar* grammar, GenerationStats* stats = nullptr);

}  // namespace mg
