// bench/llama: LoRA fwd+bwd vs PyTorch eager (same config, same run), MFU against a
// matmul peak measured here, KV-cache generation vs recomputing the prefix, and the
// peak RSS of loading a ~1B-parameter bf16 checkpoint (measured in a child process).
// Usage: llama_bench [--threads N] [--iters N] [--skip-rss] [--rss-layers L] [--gen-sample K] [--profile F]
// (tmp files under $TMPDIR; --gen-sample K times every K-th recompute step only;
// --profile writes one training step as a chrome://tracing file).
#include <spdlog/spdlog.h>
#include <torch/csrc/autograd/profiler_legacy.h>
#include <dlfcn.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>

#include "bench/common/baseline_env.h"
#include "bench/common/bench_util.h"
#include "trainer/llama/decode_gemv.h"
#include "trainer/llama/llama_model.h"
#include "trainer/runtime/kernel_choice.h"
#include "trainer/runtime/start_runtime.h"

namespace mg {
namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Best fp32 GEMM rate over a few 2048^3 products into a preallocated result: the
// "peak" MFU is measured against.
double matmul_peak_flops() {
  torch::Tensor a = torch::randn({2048, 2048}), b = torch::randn({2048, 2048}), c = torch::empty({2048, 2048});
  torch::mm_out(c, a, b);
  double best = 0;
  for (int i = 0; i < 5; ++i) {
    auto t0 = Clock::now();
    torch::mm_out(c, a, b);
    best = std::max(best, 2.0 * 2048 * 2048 * 2048 / seconds_since(t0));
  }
  return best;
}

// The same product through oneDNN's sgemm when libtorch has loaded libdnnl (0 if not):
// on AVX-512 machines its kernels outrun Debian's OpenBLAS, which runs AVX2 code, so the
// MFU is also reported against this higher peak.
double dnnl_peak_flops() {
  using sgemm_fn = int (*)(char, char, int64_t, int64_t, int64_t, float, const float*, int64_t, const float*,
                           int64_t, float, float*, int64_t);
  const auto sgemm = reinterpret_cast<sgemm_fn>(dlsym(RTLD_DEFAULT, "dnnl_sgemm"));
  if (!sgemm) return 0;
  const int64_t n = 2048;
  torch::Tensor a = torch::randn({n, n}), b = torch::randn({n, n}), c = torch::empty({n, n});
  auto run = [&] {
    return sgemm('N', 'N', n, n, n, 1.0f, a.data_ptr<float>(), n, b.data_ptr<float>(), n, 0.0f, c.data_ptr<float>(), n);
  };
  if (run() != 0) return 0;
  double best = 0;
  for (int i = 0; i < 5; ++i) {
    auto t0 = Clock::now();
    run();
    best = std::max(best, 2.0 * n * n * n / seconds_since(t0));
  }
  return best;
}

LlamaConfig train_config() {
  LlamaConfig c;
  c.hidden_size = 512, c.intermediate_size = 1536, c.num_hidden_layers = 8;
  c.num_attention_heads = c.num_key_value_heads = 8, c.head_dim = 64, c.vocab_size = 32000;
  c.max_position_embeddings = 512, c.rms_norm_eps = 1e-5;
  return c;
}

// Matmul FLOPs of one LoRA training step (forward + backward; frozen weights get input
// gradients only, LoRA gets input and weight gradients; attention as computed, full T x T).
double train_step_flops(const LlamaConfig& c, const LoraOptions& lo, int64_t B, int64_t T) {
  const double H = c.hidden_size, I = c.intermediate_size, q = c.num_attention_heads * c.head_dim;
  const double kv = c.num_key_value_heads * c.head_dim, L = c.num_hidden_layers;
  const double linear = L * (H * q + 2 * H * kv + q * H + 3 * H * I) + c.vocab_size * H;
  const double lora = double(lora_parameter_count(c, lo));
  const double attn = L * 2.0 * T * q;
  const double tokens = double(B * T);
  return 2 * tokens * (linear + lora + attn) + 2 * tokens * (linear + 2 * lora + 2 * attn);
}

double cpp_train_tokens_per_s(const std::string& dir, const LoraOptions& lo, int64_t B, int64_t T, int iters,
                              const std::string& profile) {
  ModelOptions mo;
  mo.compute_dtype = "float32";
  LoadedLlama m = load_llama(dir, mo, &lo);
  m.model->train();
  torch::manual_seed(0);
  torch::Tensor tokens = torch::randint(0, m.config.vocab_size, {B, T}, torch::kInt64);
  // The fine-tuning step as `finetune` runs it (summed_token_loss): hidden states, then
  // the chunked head loss over every position that predicts a next token.
  torch::Tensor targets = tokens.narrow(1, 1, T - 1).reshape({-1});
  auto step = [&] {
    torch::Tensor hidden = m.model->forward_hidden(tokens);
    torch::Tensor loss = m.model->token_loss(hidden.narrow(1, 0, T - 1).reshape({-1, m.config.hidden_size}), targets);
    loss.backward();
    for (auto& p : m.model->parameters()) p.mutable_grad() = torch::Tensor();
  };
  step();
  if (!profile.empty()) {  // one step as a chrome://tracing file, for finding where time goes
    torch::autograd::profiler::RecordProfile guard(profile);
    step();
  }
  auto t0 = Clock::now();
  for (int i = 0; i < iters; ++i) step();
  return double(B * T * iters) / seconds_since(t0);
}

double eager_train_tokens_per_s(const std::string& env, const LlamaConfig& c, const LoraOptions& lo, int64_t B,
                                int64_t T, int iters) {
  const std::string cmd = env + "/usr/bin/python3 " + std::string(MG_BENCH_DIR) + "/eager_lora_bench.py " +
                          std::to_string(c.hidden_size) + " " + std::to_string(c.intermediate_size) + " " +
                          std::to_string(c.num_hidden_layers) + " " + std::to_string(c.num_attention_heads) + " " +
                          std::to_string(c.vocab_size) + " " + std::to_string(T) + " " + std::to_string(B) + " " +
                          std::to_string(lo.rank) + " " + std::to_string(iters) + " " +
                          std::to_string(torch::get_num_threads()) + " 2>&1";
  const std::string out = bench::run_capture(cmd);
  const auto pos = out.find("tokens_per_s ");
  if (pos == std::string::npos) {
    std::cerr << "eager baseline failed:\n" << out << "\n";
    return 0;
  }
  return std::stod(out.substr(pos + 13));
}

// Greedy generation of `n` tokens after a `prompt`-token prefix, with and without cache.
std::pair<double, double> generation_tokens_per_s(const std::string& dir, int64_t prompt, int64_t n, int64_t sample) {
  LoadedLlama m = load_llama(dir, ModelOptions(), nullptr);
  m.model->eval();
  torch::NoGradGuard g;
  torch::manual_seed(1);
  torch::Tensor p = torch::randint(0, m.config.vocab_size, {1, prompt}, torch::kInt64);
  auto t0 = Clock::now();
  KvCache cache = m.model->new_cache(1, prompt + n);
  std::vector<int64_t> cached;
  torch::Tensor logits = m.model->forward_cached(p, cache);
  for (int64_t i = 0; i < n; ++i) {
    cached.push_back(logits[0][-1].argmax().item<int64_t>());
    if (i + 1 < n) logits = m.model->forward_cached(torch::full({1, 1}, cached.back(), torch::kInt64), cache);
  }
  const double with_cache = double(n) / seconds_since(t0);
  // Recompute: step i runs the whole prefix (prompt + i tokens). With sample > 1 only
  // every sample-th step is timed and each timed step stands for `sample` steps (the
  // cost grows smoothly with i); the tokens fed are the cached run's, so both paths
  // see the same sequences.
  double total = 0;
  for (int64_t i = 0; i < n; i += sample) {
    torch::Tensor seq = torch::cat({p, torch::tensor(std::vector<int64_t>(cached.begin(), cached.begin() + i),
                                                     torch::kInt64).view({1, i})}, 1);
    auto ts = Clock::now();
    const int64_t next = m.model->forward(seq)[0][-1].argmax().item<int64_t>();
    total += seconds_since(ts) * double(std::min(sample, n - i));
    if (next != cached[i]) std::cerr << "warning: recomputed token " << i << " differs from the cached run\n";
  }
  return {with_cache, double(n) / total};
}

// Child mode: load (weights stay bf16, mmap'd), then one short forward that touches
// every weight; print the high-water marks.
int load_rss_child(const std::string& dir) {
  const int64_t before = bench::status_kib("VmRSS:");
  LoadedLlama m = load_llama(dir, ModelOptions(), nullptr);
  const int64_t after_load = bench::status_kib("VmHWM:");
  torch::NoGradGuard g;
  m.model->forward(torch::ones({1, 8}, torch::kInt64));
  std::printf("rss_before_kib %lld\nhwm_load_kib %lld\nhwm_forward_kib %lld\n", (long long)before,
              (long long)after_load, (long long)bench::status_kib("VmHWM:"));
  return 0;
}

void print_row(const std::string& what, const std::string& ours, const std::string& base, double ratio,
               const std::string& target) {
  std::printf("%-44s %16s %16s %8.2fx  %s\n", what.c_str(), ours.c_str(), base.c_str(), ratio, target.c_str());
}

std::string num(double v, const char* unit) {
  char b[64];
  std::snprintf(b, sizeof b, "%.1f %s", v, unit);
  return b;
}

}  // namespace
}  // namespace mg

int main(int argc, char** argv) {
  using namespace mg;
  start_runtime(argv);
  spdlog::set_level(spdlog::level::warn);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  // libtorch's default thread count follows cpuinfo's core count, which some VMs report
  // as half the CPUs; default to every CPU this process may run on (both runs get it).
  int iters = 3, rss_layers = 16, gen_sample = 1, threads = int(std::thread::hardware_concurrency());
  bool skip_rss = false;
  std::string profile;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--load-rss" && i + 1 < argc) return load_rss_child(argv[i + 1]);
    if (a == "--iters" && i + 1 < argc) iters = std::stoi(argv[++i]);
    else if (a == "--rss-layers" && i + 1 < argc) rss_layers = std::stoi(argv[++i]);
    else if (a == "--gen-sample" && i + 1 < argc) gen_sample = std::max(1, std::stoi(argv[++i]));
    else if (a == "--skip-rss") skip_rss = true;
    else if (a == "--threads" && i + 1 < argc) threads = std::stoi(argv[++i]);
    else if (a == "--profile" && i + 1 < argc) profile = argv[++i];
  }
  torch::set_num_threads(std::max(1, threads));
  const fs::path tmp = fs::temp_directory_path() / ("mg_llama_bench_" + std::to_string(getpid()));
  const LlamaConfig c = train_config();
  write_random_llama((tmp / "d512").string(), c, 1, DType::F32);
  LoraOptions lo;  // r 64, alpha 16 on q_proj, v_proj
  lo.dropout = 0.0;
  const int64_t B = 4, T = 256;
  std::printf("threads %d; d512 / 8 layers / 32k vocab / seq 256 / micro-batch 4 / LoRA r 64 on q,v\n",
              torch::get_num_threads());
  const double peak = matmul_peak_flops(), dnnl_peak = dnnl_peak_flops();
  const double ours = cpp_train_tokens_per_s((tmp / "d512").string(), lo, B, T, iters, profile);
  const double eager = eager_train_tokens_per_s(bench::user_environment(), c, lo, B, T, iters);
  const double tuned = eager_train_tokens_per_s(bench::runtime_environment(), c, lo, B, T, iters);
  const double mfu = ours * train_step_flops(c, lo, B, T) / double(B * T) / peak;
  const double eager_mfu = eager * train_step_flops(c, lo, B, T) / double(B * T) / peak;
  auto [cached, recompute] = generation_tokens_per_s((tmp / "d512").string(), 16, 200, gen_sample);
  std::printf("\n%-44s %16s %16s %9s  %s\n", "benchmark", "ours", "baseline", "ratio", "target");
  print_row("LoRA fwd+bwd tokens/s (vs PyTorch eager)", num(ours, "tok/s"), num(eager, "tok/s"),
            eager > 0 ? ours / eager : 0, ">= 1.5x");
  print_row("  (vs eager in the runtime's environment)", num(ours, "tok/s"), num(tuned, "tok/s"),
            tuned > 0 ? ours / tuned : 0, "");
  print_row("MFU vs torch::mm peak " + num(peak / 1e9, "GFLOP/s"), num(100 * mfu, "%"), num(100 * eager_mfu, "%"),
            mfu, ">= 0.6");
  if (dnnl_peak > 0)
    print_row("MFU vs oneDNN sgemm peak " + num(dnnl_peak / 1e9, "GFLOP/s"), num(100 * mfu * peak / dnnl_peak, "%"),
              num(100 * eager_mfu * peak / dnnl_peak, "%"), mfu * peak / dnnl_peak, "");
  if (gen_sample > 1) std::printf("(recompute timed on every %d-th step, scaled)\n", gen_sample);
  print_row("generation 200 tokens: KV cache vs recompute", num(cached, "tok/s"), num(recompute, "tok/s"),
            cached / recompute, ">= 10x");
  std::printf("(decoding's small products: %s, the per-CPU kernel choice cached in %s)\n",
              decode_gemv_pays() ? "decode_gemv" : "torch::linear", kernel_cache_path().c_str());
  if (!skip_rss) {
    LlamaConfig big = train_config();
    big.hidden_size = 2048, big.intermediate_size = 5632, big.num_hidden_layers = rss_layers;
    big.num_attention_heads = big.num_key_value_heads = 16, big.head_dim = 128, big.max_position_embeddings = 2048;
    const std::string dir = (tmp / "1b").string();
    write_random_llama(dir, big, 2, DType::BF16, uint64_t(512) << 20);
    uint64_t bytes = 0;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".safetensors") bytes += fs::file_size(e.path());
    const std::string out = bench::run_capture(std::string(argv[0]) + " --load-rss " + dir);
    const double load = double(bench::field_of(out, "hwm_load_kib")) * 1024, fwd = double(bench::field_of(out, "hwm_forward_kib")) * 1024;
    const double before = double(bench::field_of(out, "rss_before_kib")) * 1024;
    std::printf("checkpoint: %lld parameters, %.2f GB bf16 in %s\n", (long long)base_parameter_count(big),
                double(bytes) / 1e9, dir.c_str());
    print_row("peak RSS after load (vs file size)", num(load / 1e9, "GB"), num(double(bytes) / 1e9, "GB"),
              load / double(bytes), "<= 1.15x");
    print_row("peak RSS after a forward (vs file size)", num(fwd / 1e9, "GB"), num(double(bytes) / 1e9, "GB"),
              fwd / double(bytes), "<= 1.15x");
    print_row("  of which process baseline before load", num(before / 1e9, "GB"), "", before / double(bytes), "");
  }
  fs::remove_all(tmp);
  return 0;
}
