// bench_vqvae [--threads N] [--steps S] [--batch B] [--window T] [--clips C] [--clip-len L]
//             [--device cpu|cuda] [--python python3]
// Training step (EMA quantizer forward, SmoothL1 + commit + velocity loss, backward,
// AdamW) of the paper-size VQ-VAE at B x T windows, and encode throughput for clips of
// L frames, against tests/.../torch_baseline.py (PyTorch eager, same thread count)
// run from here. Prints one table of absolute rates and ratios. The training step runs
// twice: with the Winograd k3 convolutions (trainer/vqvae/winograd_conv1d.h) and with
// torch::conv1d everywhere; the FLOPs of both algorithms are printed, and the path that
// vqvae.train.conv_algorithm: auto (the default) takes on this CPU. The
// Winograd path allocates ~20 MB of transform buffers per layer per step, so it only pays
// off under the caching CPU allocator (trainer/runtime; this program and `motiongpt`
// install it): with glibc's allocator every step page-faults those buffers in again.
// The eager baseline runs in the user's environment and in the runtime's
// (bench/common/baseline_env.h).
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>

#include "bench/common/baseline_env.h"
#include "trainer/runtime/kernel_choice.h"
#include "trainer/runtime/start_runtime.h"
#include "trainer/vqvae/vqvae_model.h"
#include "trainer/training/adamw.h"
#include "trainer/vqvae/winograd_conv1d.h"

namespace {
namespace F = torch::nn::functional;
using clock_type = std::chrono::steady_clock;

double seconds_since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

std::map<std::string, double> run_python(const std::string& env, const std::string& python, int threads, int batch,
                                         int window, int steps, int clips, int clip_len) {
  const std::string cmd = env + python + " " MOTIONGPT_SOURCE_DIR "/bench/vqvae/torch_baseline.py " +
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

// FLOPs of one training step's convolutions (forward + input gradient + weight gradient;
// the first layer's input needs no gradient), direct vs Winograd for the k3 layers
// (the Winograd count is its GEMMs; the transforms add O(N C T) adds, well under 1%).
struct StepFlops {
  double direct = 0, winograd = 0, k3_direct = 0;
};

StepFlops step_flops(const mg::VqvaeModelOptions& o, int feat, int64_t n, int64_t t) {
  StepFlops f;
  bool first = true;
  auto conv = [&](int64_t cin, int64_t cout, int k, int64_t t_out, int64_t dil) {
    const double passes = first ? 2.0 : 3.0;
    first = false;
    const double per_mac = 2.0 * double(n) * double(cin) * double(cout) * passes;
    const double direct = per_mac * double(k) * double(t_out);
    f.direct += direct;
    if (k == 3) {
      f.k3_direct += direct;
      const int m = mg::winograd_pick_tile(t_out, dil);
      f.winograd += per_mac * double(mg::conv1d_k3_winograd_macs(t_out, dil, m));
    } else {
      f.winograd += direct;
    }
  };
  std::vector<int64_t> dil;
  for (int i = 0, d = 1; i < o.depth; ++i, d *= o.dilation_growth) dil.push_back(d);
  if (o.reverse_dilation) std::reverse(dil.begin(), dil.end());
  auto resnet = [&](int64_t len) {
    for (int64_t d : dil) {
      conv(o.width, o.width, 3, len, d);
      conv(o.width, o.width, 1, len, 1);
    }
  };
  int64_t len = t;
  conv(feat, o.width, 3, len, 1);
  for (int i = 0; i < o.down_t; ++i) {
    len /= o.stride_t;
    conv(o.width, o.width, 2 * o.stride_t, len, 1);
    resnet(len);
  }
  conv(o.width, o.code_dim, 3, len, 1);
  conv(o.code_dim, o.width, 3, len, 1);
  for (int i = 0; i < o.down_t; ++i) {
    resnet(len);
    len *= o.stride_t;
    conv(o.width, o.width, 3, len, 1);
  }
  conv(o.width, o.width, 3, len, 1);
  conv(o.width, feat, 3, len, 1);
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  mg::start_runtime(argv, mg::OmpWork::mostly_openmp);  // the OpenMP defaults vqvae-train gets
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
  mg::AdamW opt(params, {0.9, 0.99, 1e-8, 0.0});
  auto x = torch::randn({batch, window, 263}).to(dev);
  auto sync = [&] {
    if (dev.is_cuda()) torch::cuda::synchronize();
  };
  double t_fwd = 0, t_bwd = 0, t_opt = 0;
  auto step = [&](int64_t t) {
    auto t0 = clock_type::now();
    opt.zero_grad();
    mg::VqForward out = model->forward(x, uint64_t(t));
    auto dr = out.recon.slice(1, 1) - out.recon.slice(1, 0, -1);
    auto dx = x.slice(1, 1) - x.slice(1, 0, -1);
    auto loss = F::smooth_l1_loss(out.recon, x) + 0.02 * out.commit + 0.5 * F::smooth_l1_loss(dr, dx);
    sync();
    auto t1 = clock_type::now();
    loss.backward();
    sync();
    auto t2 = clock_type::now();
    opt.step(2e-4);
    sync();
    t_fwd += std::chrono::duration<double>(t1 - t0).count();
    t_bwd += std::chrono::duration<double>(t2 - t1).count();
    t_opt += seconds_since(t2);
  };
  // Training windows/s with the Winograd k3 convolutions (`winograd` true) or torch::conv1d.
  auto train_rate = [&](bool winograd, double phases[3]) {
    mg::set_winograd(model, winograd);
    step(1);  // warm-up (and codebook init)
    sync();
    t_fwd = t_bwd = t_opt = 0;
    auto t0 = clock_type::now();
    for (int s = 0; s < steps; ++s) step(s + 2);
    sync();
    const double secs = seconds_since(t0);
    phases[0] = t_fwd / steps * 1e3, phases[1] = t_bwd / steps * 1e3, phases[2] = t_opt / steps * 1e3;
    return double(batch) * steps / secs;
  };
  double ph_wino[3], ph_direct[3];
  const double train_rate_direct = train_rate(false, ph_direct);
  const double train_rate_wino = train_rate(true, ph_wino);

  model->eval();
  auto clip = torch::randn({1, clip_len, 263}).to(dev);
  model->encode(clip);
  auto t0 = clock_type::now();
  for (int c = 0; c < clips; ++c) model->encode(clip).to(torch::kCPU);
  const double tok_rate = clips / seconds_since(t0);

  using Rates = std::map<std::string, double>;
  const Rates py = dev.is_cuda() ? Rates{}
                                 : run_python(mg::bench::user_environment(), a["python"], threads, batch,
                                              window, steps, clips, clip_len);
  const Rates py_rt = dev.is_cuda() ? Rates{}
                                    : run_python(mg::bench::runtime_environment(), a["python"], threads,
                                                 batch, window, steps, clips, clip_len);
  const StepFlops fl = step_flops(mg::VqvaeModelOptions{}, 263, batch, window);
  std::printf("VQ-VAE paper size (19.4M params), %s, %d threads, batch %d x %d frames, %d steps\n",
              a["device"].c_str(), threads, batch, window, steps);
  std::printf("%-34s %14s %14s %8s\n", "measure", "libtorch C++", "PyTorch eager", "ratio");
  auto row = [&](const char* name, double ours, const char* key, const Rates& baseline = {}) {
    const Rates& b = baseline.empty() ? py : baseline;
    const double base = b.count(key) ? b.at(key) : 0.0;
    std::printf("%-34s %14.2f %14.2f %8s\n", name, ours, base,
                base > 0 ? (std::to_string(ours / base).substr(0, 5) + "x").c_str() : "n/a");
  };
  row("train windows/s (Winograd k3)", train_rate_wino, "train_windows_per_s");
  row("train windows/s (torch::conv1d)", train_rate_direct, "train_windows_per_s");
  row("tokenize clips/s (196 fr.)", tok_rate, "tokenize_clips_per_s");
  std::printf("eager in the runtime's environment:\n");
  row("  train windows/s (Winograd k3)", train_rate_wino, "train_windows_per_s", py_rt);
  row("  tokenize clips/s (196 fr.)", tok_rate, "tokenize_clips_per_s", py_rt);
  std::printf("step ms (forward / backward / AdamW): Winograd %.1f / %.1f / %.1f, "
              "torch::conv1d %.1f / %.1f / %.1f\n",
              ph_wino[0], ph_wino[1], ph_wino[2], ph_direct[0], ph_direct[1], ph_direct[2]);
  std::printf("conv GFLOP per training step: direct %.1f (k3 layers %.1f), Winograd %.1f (%.2fx fewer)\n",
              fl.direct / 1e9, fl.k3_direct / 1e9, fl.winograd / 1e9, fl.direct / fl.winograd);
  std::printf("conv_algorithm auto on this CPU: %s (the per-CPU kernel choice vqvae_winograd/2, cached in %s)\n",
              mg::winograd_training_pays() ? "winograd" : "direct", mg::kernel_cache_path().c_str());
  return 0;
}
