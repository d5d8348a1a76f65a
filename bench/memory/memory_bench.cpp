// memory_bench [--dir DIR] [--layers N] [--seq T] [--compute float32|bfloat16]
//              [--modes plain,checkpointing,int8,int8+checkpointing]
// Peak RSS (VmHWM) and time of one LoRA fwd+bwd step (micro-batch 1, seq 128, r 64 on
// q_proj and v_proj, dropout 0.05, mean next-token loss) on a random LLaMA-7B-shaped
// checkpoint in the Hugging Face layout (bf16, 2 GB shards), written to DIR once and
// reused. Each mode runs in a child process of its own, so each peak is that mode's. The
// process's resident size before loading is printed too (libtorch alone is ~0.3 GB).
// Targets (issue: real model sizes): checkpointing <= 1.2x the weights' bytes; int8 <=
// 0.65x the bf16 figure of the same mode.
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/common/bench_util.h"
#include "trainer/llama/llama_model.h"
#include "trainer/runtime/start_runtime.h"

namespace fs = std::filesystem;

namespace mg {
namespace {

using bench::cpu_name;
using bench::field_of;
using bench::run_capture;
using bench::status_kib;

LlamaConfig seven_b(int64_t layers) {
  LlamaConfig c;
  c.hidden_size = 4096;
  c.intermediate_size = 11008;
  c.num_attention_heads = c.num_key_value_heads = 32;
  c.head_dim = 128;
  c.num_hidden_layers = layers;
  c.vocab_size = 32000;
  c.max_position_embeddings = 2048;
  c.rms_norm_eps = 1e-6;
  c.tie_word_embeddings = false;
  return c;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Child: one step in `mode`; prints key value lines.
int child(const std::string& dir, const std::string& mode, int64_t seq, const std::string& compute) {
  const int64_t before = status_kib("VmRSS:");
  ModelOptions m;
  m.weights_dtype = mode.rfind("int8", 0) == 0 ? "int8" : "auto";
  m.compute_dtype = compute;
  LoraOptions lo;  // r 64, alpha 16, dropout 0.05 on q_proj, v_proj: the paper's
  const auto t_load = std::chrono::steady_clock::now();
  LoadedLlama llama = load_llama(dir, m, &lo);
  const double load_s = seconds_since(t_load);
  const int64_t after_load = status_kib("VmHWM:");
  llama.model->set_activation_checkpointing(mode.find("checkpointing") != std::string::npos);
  llama.model->train();
  torch::manual_seed(1);
  const torch::Tensor tokens = torch::randint(0, llama.config.vocab_size, {1, seq}, torch::kInt64);
  const auto t0 = std::chrono::steady_clock::now();
  const torch::Tensor hidden = llama.model->forward_hidden(tokens);
  const torch::Tensor h = hidden.narrow(1, 0, seq - 1).reshape({seq - 1, -1});
  torch::Tensor loss = llama.model->token_loss(h, tokens.narrow(1, 1, seq - 1).reshape(-1)) / double(seq - 1);
  loss.backward();
  const double step_s = seconds_since(t0);
  double grad_norm = 0;
  for (auto& [name, p] : llama.model->lora_parameters())
    if (p.grad().defined()) grad_norm += p.grad().pow(2).sum().item<double>();
  std::printf("rss_before_kib %lld\nhwm_load_kib %lld\nhwm_step_kib %lld\nload_s %.2f\nstep_s %.2f\nloss %.6f\n"
              "grad_norm %.6e\n",
              (long long)before, (long long)after_load, (long long)status_kib("VmHWM:"), load_s, step_s,
              loss.item<double>(), std::sqrt(grad_norm));
  return 0;
}

}  // namespace
}  // namespace mg

int main(int argc, char** argv) {
  using namespace mg;
  start_runtime(argv);
  spdlog::set_level(spdlog::level::warn);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  // every CPU this process may run on, in the parent and (inherited flag) each child
  torch::set_num_threads(int(std::thread::hardware_concurrency()));
  std::string dir = (fs::temp_directory_path() / "mg_llama7b_bf16").string(), compute = "float32";
  std::string modes = "plain,checkpointing,int8,int8+checkpointing";
  int64_t layers = 32, seq = 128;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--child" && i + 2 < argc) {
      for (int k = i + 3; k + 1 < argc; ++k) {
        if (std::string(argv[k]) == "--seq") seq = std::stoll(argv[k + 1]);
        if (std::string(argv[k]) == "--compute") compute = argv[k + 1];
      }
      return child(argv[i + 1], argv[i + 2], seq, compute);
    }
    if (a == "--dir" && i + 1 < argc) dir = argv[++i];
    else if (a == "--layers" && i + 1 < argc) layers = std::stoll(argv[++i]);
    else if (a == "--seq" && i + 1 < argc) seq = std::stoll(argv[++i]);
    else if (a == "--compute" && i + 1 < argc) compute = argv[++i];
    else if (a == "--modes" && i + 1 < argc) modes = argv[++i];
  }
  const LlamaConfig c = seven_b(layers);
  if (!fs::exists(dir + "/config.json")) {
    std::printf("writing a random %lld-parameter bf16 checkpoint to %s ...\n", (long long)base_parameter_count(c),
                dir.c_str());
    write_random_llama(dir, c, 7, DType::BF16, uint64_t(2) << 30);
  }
  uint64_t bytes = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".safetensors") bytes += fs::file_size(e.path());
  std::printf("CPU: %s, %d threads; %lld layers, H 4096, seq %lld, micro-batch 1, LoRA r 64 on q,v; compute %s\n",
              cpu_name().c_str(), torch::get_num_threads(), (long long)layers, (long long)seq, compute.c_str());
  std::printf("weights: %.2f GB bf16\n\n", double(bytes) / 1e9);
  std::printf("| mode | peak RSS step | vs weights | peak RSS after load | step s | tokens/s | loss | LoRA grad norm |\n"
              "|---|---|---|---|---|---|---|---|\n");
  std::stringstream list(modes);
  for (std::string mode; std::getline(list, mode, ',');) {
    const std::string out = run_capture(std::string(argv[0]) + " --child " + dir + " " + mode + " --seq " +
                                        std::to_string(seq) + " --compute " + compute);
    const double hwm = field_of(out, "hwm_step_kib") * 1024, load = field_of(out, "hwm_load_kib") * 1024;
    const double step = field_of(out, "step_s");
    if (hwm <= 0) {
      std::printf("| %s | failed: %s |\n", mode.c_str(), out.c_str());
      continue;
    }
    std::printf("| %s | %.2f GB | %.2fx | %.2f GB | %.1f | %.2f | %.4f | %.4e |\n", mode.c_str(), hwm / 1e9,
                hwm / double(bytes), load / 1e9, step, double(seq) / step, field_of(out, "loss"),
                field_of(out, "grad_norm"));
  }
  return 0;
}
