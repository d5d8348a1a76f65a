// bench/generate: tokens/s of generate_tokens (the reference sampler: temperature 0.8,
// top-k 200) with the KV cache vs the same sampler re-running the whole prefix every
// step (use_cache = false, the reference's way), at batch 1 and 16, on a random LLaMA
// written here. EOS is disabled (eos_id -1) so every row makes exactly N tokens.
// The no-cache baseline may run fewer steps (--baseline-new): its cost per step grows
// with the sequence, so its time for the full N is extrapolated from the measured
// per-position rate: t(N) = t(n) * sum_{i<N}(P+i) / sum_{i<n}(P+i). Both the measured and
// the extrapolated figure are printed.
// Usage: bench_generate [--hidden 512] [--layers 8] [--vocab 32000] [--prompt 64]
//                       [--new 200] [--baseline-new 20]        (tmp files under $TMPDIR)
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

#include "trainer/generate/token_generator.h"
#include "trainer/llama/llama_model.h"
#include "trainer/runtime/start_runtime.h"

namespace mg {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Args {
  int64_t hidden = 512, layers = 8, vocab = 32000, prompt = 64, n = 200, baseline_n = 20;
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
    else throw std::runtime_error("unknown flag " + k);
  }
  return a;
}

// Seconds to generate `n` tokens for each of `batch` prompts of `prompt` tokens.
double time_generation(LlamaModel& m, const Args& a, int64_t batch, int64_t n, bool cache) {
  std::vector<std::vector<int64_t>> prompts;
  std::vector<uint64_t> seeds;
  for (int64_t b = 0; b < batch; ++b) {
    std::vector<int64_t> row;
    for (int64_t i = 0; i < a.prompt; ++i) row.push_back(1 + (i * 7919 + b * 104729) % (a.vocab - 1));
    prompts.push_back(row);
    seeds.push_back(uint64_t(b + 1));
  }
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

// sum_{i<n} (P + i): positions a no-cache run feeds the model over n steps.
double positions(int64_t p, int64_t n) { return double(n) * double(p) + double(n) * double(n - 1) / 2; }

}  // namespace
}  // namespace mg

int main(int argc, char** argv) {
  using namespace mg;
  start_runtime(argv);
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
  for (int64_t batch : {1, 16}) {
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
  fs::remove_all(dir);
  return 0;
}
