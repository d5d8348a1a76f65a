// bench/generate: tokens/s of generate_tokens (the reference sampler: temperature 0.8,
// top-k 200) with the KV cache vs the same sampler re-running the whole prefix every
// step (use_cache = false, the reference's way), at batch 1 and 16, on a random LLaMA
// written here. EOS is disabled (eos_id -1) so every row makes exactly N tokens.
// The no-cache baseline may run fewer steps (--baseline-new): its cost per step grows
// with the sequence, so its time for the full N is extrapolated from the measured
// per-position rate: t(N) = t(n) * sum_{i<N}(P+i) / sum_{i<n}(P+i). Both the measured and
// the extrapolated figure are printed.
// Then batching: --items prompts whose answers have a realistic spread of lengths
// (HumanML3D's 40-196 frames are 10-49 codes, drawn uniformly; the LLaMA tokenizer spells
// a code and its comma in ~3.8 tokens, so 38-186 tokens, each prompt's limit set by
// max_new_tokens_of), decoded 16 at a time with static batching (the next 16 start when
// the whole batch has ended: today's baseline) and with continuous batching (a finished
// row's slot goes to the next prompt at once), in the same invocation: tokens/s, items/s
// and the share of batch rows that were decoding. Both must give every prompt the same
// answer.
// Usage: bench_generate [--hidden 512] [--layers 8] [--vocab 32000] [--prompt 64]
//                       [--new 200] [--baseline-new 20] [--items 64] [--slots 16]
//                       [--only-batching 0|1]                    (tmp files under $TMPDIR)
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/random.h"
#include "trainer/generate/token_generator.h"
#include "trainer/llama/llama_model.h"
#include "trainer/runtime/compute_threads.h"
#include "trainer/runtime/start_runtime.h"

namespace mg {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Args {
  int64_t hidden = 512, layers = 8, vocab = 32000, prompt = 64, n = 200, baseline_n = 20, items = 64, slots = 16,
          only_batching = 0;
};

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string k = argv[i];
    const int64_t v = std::stoll(argv[i + 1]);
    if (k == "--hidden") a.hidden = v;
    else if (k == "--layers") a.layers = v;
    else if (k == "--vocab") a.vocab = v;
    else if (k == "--prompt") a.prompt = v;
    else if (k == "--new") a.n = v;
    else if (k == "--baseline-new") a.baseline_n = v;
    else if (k == "--items") a.items = v;
    else if (k == "--slots") a.slots = v;
    else if (k == "--only-batching") a.only_batching = v;
    else throw std::runtime_error("unknown flag " + k);
  }
  return a;
}

// Prompt b of the benchmark: `prompt` made-up tokens.
std::vector<int64_t> bench_prompt(const Args& a, int64_t b) {
  std::vector<int64_t> row;
  for (int64_t i = 0; i < a.prompt; ++i) row.push_back(1 + (i * 7919 + b * 104729) % (a.vocab - 1));
  return row;
}

// Seconds to generate `n` tokens for each of `batch` prompts of `prompt` tokens.
double time_generation(LlamaModel& m, const Args& a, int64_t batch, int64_t n, bool cache) {
  std::vector<std::vector<int64_t>> prompts;
  std::vector<uint64_t> seeds;
  for (int64_t b = 0; b < batch; ++b) prompts.push_back(bench_prompt(a, b)), seeds.push_back(uint64_t(b + 1));
  TokenGenerationOptions opt;
  opt.sampling = {0.8, 200, 1.0};
  opt.max_new_tokens = n;
  opt.use_cache = cache;
  opt.eos_id = -1;
  const auto t0 = Clock::now();
  auto out = generate_tokens(m, prompts, seeds, opt, nullptr);
  const double s = std::chrono::duration<double>(Clock::now() - t0).count();
  for (const auto& o : out)
    if (int64_t(o.tokens.size()) != n) throw std::runtime_error("a row stopped early");
  return s;
}

struct BatchingRun {
  double seconds = 0;
  GenerationStats stats;
  std::vector<GeneratedTokens> out;
};

BatchingRun run_batching(LlamaModel& m, const Args& a, const std::vector<int64_t>& limits, bool continuous) {
  std::vector<std::vector<int64_t>> prompts;
  std::vector<uint64_t> seeds;
  for (int64_t b = 0; b < a.items; ++b) prompts.push_back(bench_prompt(a, b)), seeds.push_back(uint64_t(b + 1));
  TokenGenerationOptions opt;
  opt.sampling = {0.8, 200, 1.0};
  opt.eos_id = -1;
  opt.max_new_tokens_of = limits;
  opt.slots = a.slots;
  opt.continuous = continuous;
  BatchingRun r;
  const auto t0 = Clock::now();
  r.out = generate_tokens(m, prompts, seeds, opt, nullptr, &r.stats);
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

void bench_batching(LlamaModel& m, const Args& a) {
  SplitMix64 rng(7);
  std::vector<int64_t> limits;
  int64_t tokens = 0;
  for (int64_t i = 0; i < a.items; ++i) {
    limits.push_back(int64_t(std::lround(3.8 * double(rng.between(10, 49)))));
    tokens += limits.back();
  }
  std::printf("\nbatching: %lld prompts, answers of %lld-%lld tokens (%lld in all), %lld rows at a time\n",
              (long long)a.items, (long long)*std::min_element(limits.begin(), limits.end()),
              (long long)*std::max_element(limits.begin(), limits.end()), (long long)tokens, (long long)a.slots);
  std::printf("%-12s %9s %10s %9s %7s %9s\n", "batching", "seconds", "tokens/s", "items/s", "steps", "rows busy");
  std::fflush(stdout);
  const BatchingRun st = run_batching(m, a, limits, false), co = run_batching(m, a, limits, true);
  for (const auto* r : {&st, &co}) {
    const double busy = double(r->stats.row_steps) / double(r->stats.steps * r->stats.slots);
    std::printf("%-12s %9.2f %10.1f %9.2f %7lld %8.0f%%\n", r == &st ? "static" : "continuous", r->seconds,
                double(tokens) / r->seconds, double(a.items) / r->seconds, (long long)r->stats.steps, 100 * busy);
    std::fflush(stdout);
  }
  bool same = true;
  for (size_t i = 0; i < st.out.size(); ++i) same &= st.out[i].tokens == co.out[i].tokens;
  std::printf("continuous vs static: %.2fx items/s; answers %s\n", st.seconds / co.seconds,
              same ? "identical" : "DIFFER");
  if (!same) throw std::runtime_error("continuous batching changed an answer");
}

// sum_{i<n} (P + i): positions a no-cache run feeds the model over n steps.
double positions(int64_t p, int64_t n) { return double(n) * double(p) + double(n) * double(n - 1) / 2; }

}  // namespace
}  // namespace mg

int main(int argc, char** argv) {
  using namespace mg;
  start_runtime(argv);
  set_compute_threads(threads_per_process(0, 1));  // every core of this machine
  const Args a = parse(argc, argv);
  const fs::path dir = fs::temp_directory_path() / ("mg-bench-generate-" + std::to_string(::getpid()));
  LlamaConfig c;
  c.hidden_size = a.hidden, c.intermediate_size = 3 * a.hidden, c.num_hidden_layers = a.layers;
  c.num_attention_heads = c.num_key_value_heads = std::max<int64_t>(1, a.hidden / 64);
  c.head_dim = a.hidden / c.num_attention_heads, c.vocab_size = a.vocab;
  c.max_position_embeddings = 1024, c.rms_norm_eps = 1e-5;
  write_random_llama(dir.string(), c, 1, DType::F32);
  ModelOptions mo;
  mo.compute_dtype = "float32";
  LoadedLlama lm = load_llama(dir.string(), mo, nullptr);
  lm.model->eval();
  std::printf("LLaMA d%lld / %lld layers / vocab %lld, fp32, %d torch threads; prompt %lld tokens, %lld new\n",
              (long long)a.hidden, (long long)a.layers, (long long)a.vocab, torch::get_num_threads(),
              (long long)a.prompt, (long long)a.n);
  time_generation(*lm.model, a, 1, 4, true);  // warm-up
  std::printf("%-6s %14s %22s %22s %8s\n", "batch", "cache tok/s", "no-cache tok/s (meas.)", "no-cache tok/s (extr.)", "ratio");
  for (int64_t batch : {int64_t(1), int64_t(16)}) {
    if (a.only_batching) break;
    const double with = time_generation(*lm.model, a, batch, a.n, true);
    const int64_t bn = std::min(a.baseline_n, a.n);
    const double without = time_generation(*lm.model, a, batch, bn, false);
    const double without_full = without * positions(a.prompt, a.n) / positions(a.prompt, bn);
    const double cache_rate = double(batch * a.n) / with;
    const double base_meas = double(batch * bn) / without, base_extr = double(batch * a.n) / without_full;
    std::printf("%-6lld %14.1f %15.1f (%3lld st) %22.1f %7.1fx\n", (long long)batch, cache_rate, base_meas,
                (long long)bn, base_extr, cache_rate / base_extr);
    std::fflush(stdout);
  }
  bench_batching(*lm.model, a);
  fs::remove_all(dir);
  return 0;
}
