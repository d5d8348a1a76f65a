// bench_vqvae [--threads N] [--steps S] [--batch B] [--window T] [--clips C] [--clip-len L]
//             [--device cpu|cuda] [--python python3]
// Training step (EMA quantizer forward, SmoothL1 + commit + velocity loss, backward,
// AdamW) of the paper-size VQ-VAE at B x T windows, and encode throughput for clips of
// L frames, against tests/.../torch_baseline.py (PyTorch eager, same thread count)
// run from here. Prints one table of absolute rates and ratios.
#include <torch/torch.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <string>

#include "trainer/vqvae/vqvae_model.h"
#include "trainer/vqvae/vqvae_train_state.h"

namespace {
namespace F = torch::nn::functional;
using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

std::map<std::string, double> run_python(const std::string& python, int threads, int batch,
                                         int window, int steps, int clips, int clip_len) {
  const std::string cmd = python + " " MOTIONGPT_SOURCE_DIR "/bench/vqvae/torch_baseline.py " +
                          std::to_string(threads) + " " + std::to_string(batch) + " " +
                          std::to_string(window) + " " + std::to_string(steps) + " " +
                          std::to_string(clips) + " " + std::to_string(clip_len);
  std::map<std::string, double> out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char key[64];
  double v;
  while (std::fscanf(p, "%63s %lf", key, &v) == 2) out[key] = v;
  pclose(p);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> a = {{"threads", "2"}, {"steps", "3"}, {"batch", "32"},
                                          {"window", "64"}, {"clips", "20"}, {"clip-len", "196"},
                                          {"device", "cpu"}, {"python", "/usr/bin/python3"}};
  for (int i = 1; i + 1 < argc; i += 2) a[std::string(argv[i]).substr(2)] = argv[i + 1];
  const int threads = std::stoi(a["threads"]), steps = std::stoi(a["steps"]), batch = std::stoi(a["batch"]);
  const int window = std::stoi(a["window"]), clips = std::stoi(a["clips"]), clip_len = std::stoi(a["clip-len"]);
  const torch::Device dev(a["device"] == "cuda" ? torch::kCUDA : torch::kCPU);
  torch::set_num_threads(threads);
  torch::manual_seed(0);
  mg::Vqvae model(263, mg::VqvaeModelOptions{});
  model->to(dev);
  model->train();
  std::vector<std::pair<std::string, torch::Tensor>> params;
  for (const auto& p : model->named_parameters()) params.emplace_back(p.key(), p.value());
  mg::AdamW opt(params, 0.9, 0.99, 1e-8, 0.0);
  auto x = torch::randn({batch, window, 263}).to(dev);
  auto step = [&](int64_t t) {
    opt.zero_grad();
    mg::VqForward out = model->forward(x, uint64_t(t));
    auto dr = out.recon.slice(1, 1) - out.recon.slice(1, 0, -1);
    auto dx = x.slice(1, 1) - x.slice(1, 0, -1);
    auto loss = F::smooth_l1_loss(out.recon, x) + 0.02 * out.commit + 0.5 * F::smooth_l1_loss(dr, dx);
    loss.backward();
    opt.step(t, 2e-4);
  };
  step(1);  // warm-up (and codebook init)
  if (dev.is_cuda()) torch::cuda::synchronize();
  auto t0 = clock_type::now();
  for (int s = 0; s < steps; ++s) step(s + 2);
  if (dev.is_cuda()) torch::cuda::synchronize();
  const double train_rate = double(batch) * steps / seconds_since(t0);

  model->eval();
  auto clip = torch::randn({1, clip_len, 263}).to(dev);
  model->encode(clip);
  t0 = clock_type::now();
  for (int c = 0; c < clips; ++c) model->encode(clip).to(torch::kCPU);
  const double tok_rate = clips / seconds_since(t0);

  auto py = dev.is_cuda() ? std::map<std::string, double>{}
                          : run_python(a["python"], threads, batch, window, steps, clips, clip_len);
  std::printf("VQ-VAE paper size (19.4M params), %s, %d threads, batch %d x %d frames, %d steps\n",
              a["device"].c_str(), threads, batch, window, steps);
  std::printf("%-28s %14s %14s %8s\n", "measure", "libtorch C++", "PyTorch eager", "ratio");
  auto row = [&](const char* name, double ours, const char* key) {
    const double base = py.count(key) ? py[key] : 0.0;
    std::printf("%-28s %14.2f %14.2f %8s\n", name, ours, base,
                base > 0 ? (std::to_string(ours / base).substr(0, 5) + "x").c_str() : "n/a");
  };
  row("train windows/s", train_rate, "train_windows_per_s");
  row("tokenize clips/s (196 fr.)", tok_rate, "tokenize_clips_per_s");
  return 0;
}
