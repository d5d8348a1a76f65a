// gpu_check: this project's LLaMA + LoRA path on one device and dtype, for
// bench/gpu/run_gpu_checks.sh, which compares its files with transformers + peft on the
// same GPU (bench/gpu/hf_reference.py). Builds against CPU-only and CUDA libtorch alike:
// the CUDA allocator's statistics are used only under MG_GPU_CHECK_CUDA (set by
// bench/gpu/CMakeLists.txt when libtorch exports CUDA libraries).
//
//   gpu_check write DIR [--layers N] [--hidden H] [--intermediate I] [--heads n] [--vocab V]
//       a random LLaMA in the HF layout through write_random_llama (bf16, 2 GB shards,
//       seed 7 as bench/memory), LLaMA-7B's shape unless told otherwise
//   gpu_check run DIR OUT [--device cuda] [--dtype bfloat16] [--seq 128] [--iters 10]
//                 [--warmup 2] [--prompt 32] [--decode 32] [--gen 128]
//       OUT/adapter/             LoRA r 64, alpha 16, dropout 0.05 on q_proj, v_proj with a
//                                deterministic non-zero lora_B, in the PEFT layout
//       OUT/inputs.json          the token batch (1 x seq) and the decode prompt length
//       OUT/logits.safetensors   "logits" (1, seq, V) float32 of the full forward
//       OUT/grads.safetensors    d(mean next-token loss)/d LoRA, PEFT names, float32
//       OUT/cpp.json             loss, KV-cache decoding against the full forward, LoRA
//                                fwd+bwd tokens/s and peak memory, generation tokens/s
// Logits, loss and gradients are taken in eval mode (no dropout: the reference must see
// the same function); the timed steps run in train mode (dropout 0.05), as fine-tuning.
#include <spdlog/spdlog.h>
#include <torch/torch.h>
#include <torch/version.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#if defined(MG_GPU_CHECK_CUDA)
#include <c10/cuda/CUDACachingAllocator.h>
#endif

#include "bench/common/bench_util.h"
#include "checkpoints/safetensors/safetensors.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/json.h"
#include "trainer/llama/llama_model.h"
#include "trainer/llama/peft_adapter.h"
#include "trainer/runtime/device.h"
#include "trainer/runtime/start_runtime.h"

namespace fs = std::filesystem;

namespace mg {
namespace {

using Clock = std::chrono::steady_clock;
constexpr uint64_t kWeightSeed = 7;      // bench/memory's checkpoint seed
constexpr uint64_t kTokenSeed = 2024;    // the token batch
constexpr uint64_t kLoraBSeed = 4242;    // lora_B ~ 0.1 N(0, 1)
constexpr double kLoraBScale = 0.1;      // the LoRA branch then moves q and v by ~10%

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void sync(const torch::Device& d) {
  if (d.is_cuda()) torch::cuda::synchronize(d.index());
}

// Peak memory: the CUDA caching allocator's allocated bytes (what
// torch.cuda.max_memory_allocated reports), or on CPU the process's peak RSS, which
// cannot be reset (the dry run only checks that the path runs).
const char* memory_kind(const torch::Device& d) { return d.is_cuda() ? "cuda_max_allocated" : "cpu_vmhwm"; }

void reset_peak(const torch::Device& d) {
#if defined(MG_GPU_CHECK_CUDA)
  if (d.is_cuda()) c10::cuda::CUDACachingAllocator::resetPeakStats(d.index());
#endif
}

int64_t peak_bytes(const torch::Device& d) {
#if defined(MG_GPU_CHECK_CUDA)
  if (d.is_cuda()) return c10::cuda::CUDACachingAllocator::getDeviceStats(d.index()).allocated_bytes[0].peak;
#endif
  return d.is_cuda() ? -1 : bench::status_kib("VmHWM:") * 1024;
}

int64_t current_bytes(const torch::Device& d) {
#if defined(MG_GPU_CHECK_CUDA)
  if (d.is_cuda()) return c10::cuda::CUDACachingAllocator::getDeviceStats(d.index()).allocated_bytes[0].current;
#endif
  return d.is_cuda() ? -1 : bench::status_kib("VmRSS:") * 1024;
}

LlamaConfig shape(const std::map<std::string, int64_t>& a) {
  LlamaConfig c;
  c.hidden_size = a.at("hidden");
  c.intermediate_size = a.at("intermediate");
  c.num_attention_heads = c.num_key_value_heads = a.at("heads");
  c.head_dim = c.hidden_size / c.num_attention_heads;
  c.num_hidden_layers = a.at("layers");
  c.vocab_size = a.at("vocab");
  c.max_position_embeddings = 2048;
  c.rms_norm_eps = 1e-6;
  c.tie_word_embeddings = false;
  return c;
}

void write_tensors(const std::string& path, const std::vector<std::pair<std::string, torch::Tensor>>& named) {
  SafetensorsWriter w;
  std::vector<torch::Tensor> keep;
  for (const auto& [name, t] : named) {
    keep.push_back(t.detach().to(torch::kCPU, torch::kFloat32).contiguous());
    w.add(name, DType::F32, keep.back().sizes().vec(), keep.back().data_ptr(), keep.back().nbytes());
  }
  w.write(path);
}

void clear_grads(LlamaModel& model) {
  for (auto& [name, p] : model.lora_parameters()) p.mutable_grad() = torch::Tensor();
}

// Mean next-token loss of `tokens` (1, T) through the chunked head loss.
torch::Tensor mean_loss(LlamaModel& model, const torch::Tensor& tokens, torch::Tensor* hidden_out = nullptr) {
  const int64_t T = tokens.size(1);
  const torch::Tensor hidden = model.forward_hidden(tokens);
  if (hidden_out) *hidden_out = hidden;
  const torch::Tensor h = hidden.narrow(1, 0, T - 1).reshape({T - 1, -1});
  return model.token_loss(h, tokens.narrow(1, 1, T - 1).reshape(-1)) / double(T - 1);
}

// Greedy decoding of n tokens after `prompt` (1, P) through the KV cache; the logits
// each token was chosen from are appended to `step_logits` when given.
std::vector<int64_t> greedy(LlamaModel& model, const torch::Tensor& prompt, int64_t n,
                            std::vector<torch::Tensor>* step_logits, torch::Tensor* prefill = nullptr) {
  const int64_t P = prompt.size(1);
  KvCache cache = model.new_cache(1, P + n);
  torch::Tensor lg = model.forward_cached(prompt, cache);  // (1, P, V)
  if (prefill) *prefill = lg[0];
  torch::Tensor last = lg[0][P - 1];
  std::vector<int64_t> out;
  for (int64_t i = 0; i < n; ++i) {
    if (step_logits) step_logits->push_back(last);
    out.push_back(last.argmax().item<int64_t>());
    if (i + 1 < n) last = model.forward_cached(torch::full({1, 1}, out.back(), torch::kInt64), cache)[0][0];
  }
  return out;
}

int cmd_write(const std::string& dir, const std::map<std::string, int64_t>& a) {
  const LlamaConfig c = shape(a);
  if (fs::exists(dir + "/config.json")) {
    const LlamaConfig have = read_llama_config(dir);
    if (have.hidden_size == c.hidden_size && have.intermediate_size == c.intermediate_size &&
        have.num_hidden_layers == c.num_hidden_layers && have.num_attention_heads == c.num_attention_heads &&
        have.vocab_size == c.vocab_size) {
      std::printf("gpu_check write: %s already holds this shape; kept\n", dir.c_str());
      return 0;
    }
    fs::remove_all(dir);
  }
  const auto t0 = Clock::now();
  write_random_llama(dir, c, kWeightSeed, DType::BF16, uint64_t(2) << 30);
  std::printf("gpu_check write: %lld base parameters (%lld layers, H %lld, I %lld, %lld heads, V %lld) as bf16 "
              "in %s, %.1f s\n",
              (long long)base_parameter_count(c), (long long)c.num_hidden_layers, (long long)c.hidden_size,
              (long long)c.intermediate_size, (long long)c.num_attention_heads, (long long)c.vocab_size,
              dir.c_str(), seconds_since(t0));
  return 0;
}

int cmd_run(const std::string& dir, const std::string& out, const std::map<std::string, std::string>& s,
            const std::map<std::string, int64_t>& a) {
  const torch::Device dev = resolve_device(s.at("device"));
  const int64_t T = a.at("seq"), iters = a.at("iters"), warmup = a.at("warmup");
  const int64_t P = a.at("prompt"), n_decode = a.at("decode"), n_gen = a.at("gen");
  if (T < 2 || P < 1 || P > T || n_decode < 1) throw bad_input("need seq >= 2, 1 <= prompt <= seq, decode >= 1");
  make_dirs(out);
  Json res = Json::object();
  res["device"] = dev.str();
  res["torch"] = TORCH_VERSION;
  res["compute_dtype"] = s.at("dtype");
  res["memory_kind"] = memory_kind(dev);

  // Load: the checkpoint's bf16 weights kept as they are, activations in --dtype, LoRA as
  // in the paper (r 64, alpha 16, dropout 0.05 on q_proj and v_proj).
  ModelOptions m;
  m.compute_dtype = s.at("dtype");
  LoraOptions lo;
  auto t0 = Clock::now();
  LoadedLlama llama = load_llama(dir, m, &lo, dev.str());
  sync(dev);
  LlamaModel& model = *llama.model;
  const LlamaConfig& c = llama.config;
  res["load_s"] = seconds_since(t0);
  res["weights_bytes"] = int64_t(WeightSet::open_dir(dir).total_bytes());
  res["allocated_after_load"] = current_bytes(dev);
  res["layers"] = c.num_hidden_layers;
  res["hidden"] = c.hidden_size;
  res["vocab"] = c.vocab_size;
  res["lora_parameters"] = model.trainable_parameter_count();
  {
    torch::NoGradGuard no_grad;
    at::Generator gen = at::make_generator<at::CPUGeneratorImpl>(kLoraBSeed);
    for (auto& [name, p] : model.lora_parameters())
      if (name.find("lora_B") != std::string::npos)
        p.copy_(torch::randn(p.sizes(), gen, torch::kFloat32).mul_(kLoraBScale).to(p.device(), p.scalar_type()));
  }
  save_peft_adapter(out + "/adapter", model, lo, dir);

  at::Generator tok_gen = at::make_generator<at::CPUGeneratorImpl>(kTokenSeed);
  const torch::Tensor tokens = torch::randint(0, c.vocab_size, {1, T}, tok_gen, torch::kInt64);
  {
    Json in = Json::object();
    in["tokens"] = Json::array_of(std::vector<int64_t>(tokens.data_ptr<int64_t>(), tokens.data_ptr<int64_t>() + T));
    in["prompt"] = P;
    write_file_atomically(out + "/inputs.json", in.dump() + "\n");
  }

  // 1. Logits, loss, LoRA gradients (eval mode).
  model.eval();
  clear_grads(model);
  t0 = Clock::now();
  torch::Tensor hidden;
  torch::Tensor loss = mean_loss(model, tokens, &hidden);
  loss.backward();
  torch::Tensor logits;
  {
    torch::NoGradGuard no_grad;
    logits = model.lm_head(hidden.detach());  // (1, T, V) float32
  }
  sync(dev);
  res["check_s"] = seconds_since(t0);
  res["loss"] = loss.item<double>();
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor targets = tokens.narrow(1, 1, T - 1).reshape(-1).to(dev);
    res["loss_from_logits"] =
        torch::nn::functional::cross_entropy(logits[0].narrow(0, 0, T - 1), targets).item<double>();
  }
  write_tensors(out + "/logits.safetensors", {{"logits", logits}});
  std::vector<std::pair<std::string, torch::Tensor>> grads;
  double grad_sq = 0;
  for (auto& [name, p] : model.lora_parameters()) {
    if (!p.grad().defined()) throw internal_error("no gradient for " + name);
    grads.emplace_back(name, p.grad());
    grad_sq += p.grad().to(torch::kFloat64).pow(2).sum().item<double>();
  }
  write_tensors(out + "/grads.safetensors", grads);
  res["grad_norm"] = std::sqrt(grad_sq);
  clear_grads(model);
  hidden = torch::Tensor();

  // 2. KV-cache decoding against the full forward of the same sequence: the logits each
  // decoded token was chosen from must equal (to the dtype's rounding) the full forward's
  // at that position, and each choice its argmax unless the two are within that rounding.
  {
    torch::NoGradGuard no_grad;
    const torch::Tensor prompt = tokens.narrow(1, 0, P);
    std::vector<torch::Tensor> steps;
    torch::Tensor prefill;
    const std::vector<int64_t> decoded = greedy(model, prompt, n_decode, &steps, &prefill);
    torch::Tensor seq = prompt;
    if (n_decode > 1)
      seq = torch::cat({prompt, torch::tensor(std::vector<int64_t>(decoded.begin(), decoded.end() - 1),
                                              torch::kInt64).view({1, -1})}, 1);
    const torch::Tensor full = model.forward(seq)[0];            // (P + n - 1, V)
    const torch::Tensor at_steps = full.narrow(0, P - 1, n_decode);  // predicts decoded[i]
    const torch::Tensor cached = torch::stack(steps);            // (n, V)
    const double diff_steps = (at_steps - cached).abs().max().item<double>();
    const double diff_prefill = (full.narrow(0, 0, P) - prefill).abs().max().item<double>();
    const double scale = full.abs().max().item<double>();
    const torch::Tensor full_arg = at_steps.argmax(1).cpu();
    const torch::Tensor chosen = torch::tensor(decoded, torch::kInt64);
    const torch::Tensor margin = (at_steps.amax(1) - at_steps.gather(1, chosen.to(dev).view({-1, 1})).view(-1)).cpu();
    int64_t agree = 0, first_mismatch = -1;
    double worst_margin = 0;
    for (int64_t i = 0; i < n_decode; ++i) {
      if (full_arg[i].item<int64_t>() == decoded[size_t(i)]) {
        ++agree;
      } else {
        if (first_mismatch < 0) first_mismatch = i;
        worst_margin = std::max(worst_margin, margin[i].item<double>());
      }
    }
    Json kv = Json::object();
    kv["prompt"] = P;
    kv["tokens"] = n_decode;
    kv["decoded"] = Json::array_of(decoded);
    kv["argmax_agree"] = agree;
    kv["first_mismatch"] = first_mismatch;
    kv["mismatch_max_margin"] = worst_margin;  // how far the full forward preferred its own choice
    kv["max_abs_diff_steps"] = diff_steps;
    kv["max_abs_diff_prefill"] = diff_prefill;
    kv["logit_scale"] = scale;
    res["kv_cache"] = kv;
  }

  // 3. LoRA fwd+bwd (train mode, dropout 0.05): tokens/s and peak memory of the steps.
  if (iters > 0) {
    model.train();
    auto step = [&] {
      torch::Tensor l = mean_loss(model, tokens);
      l.backward();
      clear_grads(model);
    };
    for (int64_t i = 0; i < warmup; ++i) step();
    sync(dev);
    reset_peak(dev);
    t0 = Clock::now();
    for (int64_t i = 0; i < iters; ++i) step();
    sync(dev);
    const double secs = seconds_since(t0);
    Json tr = Json::object();
    tr["seq"] = T;
    tr["micro_batch"] = 1;
    tr["iters"] = iters;
    tr["s_per_step"] = secs / double(iters);
    tr["tokens_per_s"] = double(T * iters) / secs;
    tr["peak_bytes"] = peak_bytes(dev);
    res["train"] = tr;
  }

  // 4. Generation: greedy through the KV cache, batch 1, prefill included.
  if (n_gen > 0) {
    model.eval();
    torch::NoGradGuard no_grad;
    const torch::Tensor prompt = tokens.narrow(1, 0, P);
    greedy(model, prompt, std::min<int64_t>(n_gen, 8), nullptr);  // warm-up
    sync(dev);
    t0 = Clock::now();
    const std::vector<int64_t> g = greedy(model, prompt, n_gen, nullptr);
    sync(dev);
    const double secs = seconds_since(t0);
    Json gj = Json::object();
    gj["prompt"] = P;
    gj["new_tokens"] = n_gen;
    gj["seconds"] = secs;
    gj["tokens_per_s"] = double(n_gen) / secs;
    gj["decoded"] = Json::array_of(g);
    res["generate"] = gj;
  }
  write_file_atomically(out + "/cpp.json", res.dump(2) + "\n");
  std::printf("gpu_check run: %s, %lld layers, compute %s: loss %.6f (from the logits %.6f), LoRA grad norm %.4e\n",
              dev.str().c_str(), (long long)c.num_hidden_layers, s.at("dtype").c_str(), res.at("loss").as_double(),
              res.at("loss_from_logits").as_double(), res.at("grad_norm").as_double());
  const Json& kv = res.at("kv_cache");
  std::printf("  KV cache: %lld/%lld decoded tokens are the full forward's argmax, max |logit diff| %.3g "
              "(prefill %.3g) of logits up to %.3g\n",
              (long long)kv.at("argmax_agree").as_int(), (long long)n_decode, kv.at("max_abs_diff_steps").as_double(),
              kv.at("max_abs_diff_prefill").as_double(), kv.at("logit_scale").as_double());
  if (res.contains("train"))
    std::printf("  LoRA fwd+bwd: %.1f tokens/s (%.3f s/step), peak %.2f GB (%s)\n",
                res.at("train").at("tokens_per_s").as_double(), res.at("train").at("s_per_step").as_double(),
                double(res.at("train").at("peak_bytes").as_int()) / 1e9, memory_kind(dev));
  if (res.contains("generate"))
    std::printf("  generation: %.1f tokens/s (%lld new tokens after a %lld-token prompt)\n",
                res.at("generate").at("tokens_per_s").as_double(), (long long)n_gen, (long long)P);
  return 0;
}

}  // namespace
}  // namespace mg

int main(int argc, char** argv) {
  using namespace mg;
  start_runtime(argv);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  std::map<std::string, int64_t> a = {{"layers", 32}, {"hidden", 4096}, {"intermediate", 11008}, {"heads", 32},
                                      {"vocab", 32000}, {"seq", 128}, {"iters", 10}, {"warmup", 2},
                                      {"prompt", 32}, {"decode", 32}, {"gen", 128}};
  std::map<std::string, std::string> s = {{"device", "cuda"}, {"dtype", "bfloat16"}};
  std::vector<std::string> pos;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--", 0) == 0 && i + 1 < argc) {
      const std::string key = arg.substr(2), value = argv[++i];
      if (s.count(key)) s[key] = value;
      else if (a.count(key)) a[key] = std::stoll(value);
      else return std::fprintf(stderr, "gpu_check: unknown option %s\n", arg.c_str()), 2;
    } else {
      pos.push_back(arg);
    }
  }
  try {
    if (pos.size() == 2 && pos[0] == "write") return cmd_write(pos[1], a);
    if (pos.size() == 3 && pos[0] == "run") return cmd_run(pos[1], pos[2], s, a);
  } catch (const Error& e) {
    std::fprintf(stderr, "gpu_check: %s\n", e.what());
    return e.exit_code();
  }
  std::fprintf(stderr, "usage: gpu_check write DIR [--layers N ...] | gpu_check run DIR OUT [--device D] [--dtype T] ...\n");
  return 2;
}
