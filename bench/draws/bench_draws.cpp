// bench/draws: train_dropout and draw_categorical (trainer/runtime/torch_draws.h) against
// the torch ops they reproduce, in the same invocation, on one thread (a rank's share of
// the demo's 2 cores):
// - LoRA dropout (p 0.05) on one micro-batch's projection inputs as the demo's fine-tuning
//   draws them per step: 8 rows x 140 tokens x 128 features for six projections and x 352
//   for down_proj, two layers;
// - one decoding step's sampling draws: 64 rows of a 1300-token vocabulary, a softmax over
//   the top 200 (zeros elsewhere), one torch::multinomial per row with its own generator.
// Both sides are reseeded alike and must give equal results (checked; exit 1 otherwise).
// Usage: bench_draws [--reps 20]
#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "bench/common/bench_util.h"
#include "trainer/runtime/compute_threads.h"
#include "trainer/runtime/start_runtime.h"
#include "trainer/runtime/torch_draws.h"

namespace mg {
namespace {
using Clock = std::chrono::steady_clock;

// Best of `reps` wall times of f(), in milliseconds.
double best_ms(int reps, const std::function<void()>& f) {
  double best = 1e30;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    f();
    best = std::min(best, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  return best;
}

int run(int argc, char** argv) {
  int reps = 20;
  for (int i = 1; i + 1 < argc; i += 2)
    if (std::string(argv[i]) == "--reps") reps = std::stoi(argv[i + 1]);
    else throw std::runtime_error(std::string("unknown flag ") + argv[i]);
  set_compute_threads(1);
  torch::NoGradGuard no_grad;
  std::printf("CPU: %s, 1 thread, libtorch %s MKL; best of %d\n", bench::cpu_name().c_str(),
              at::hasMKL() ? "with" : "without", reps);
  if (!exact_torch_draws(torch::zeros({1}))) {
    std::printf("this libtorch draws with MKL: train_dropout and draw_categorical are torch's ops here\n");
    return 0;
  }
  bool equal = true;

  // Dropout: the step's 14 masks.
  std::vector<torch::Tensor> inputs;
  for (int layer = 0; layer < 2; ++layer) {
    for (int proj = 0; proj < 6; ++proj) inputs.push_back(torch::randn({8, 140, 128}));
    inputs.push_back(torch::randn({8, 140, 352}));
  }
  std::vector<torch::Tensor> theirs(inputs.size()), ours(inputs.size());
  const double t_dropout = best_ms(reps, [&] {
    torch::manual_seed(7);
    for (size_t i = 0; i < inputs.size(); ++i) theirs[i] = torch::dropout(inputs[i], 0.05, true);
  });
  const double o_dropout = best_ms(reps, [&] {
    torch::manual_seed(7);
    for (size_t i = 0; i < inputs.size(); ++i) ours[i] = train_dropout(inputs[i], 0.05);
  });
  for (size_t i = 0; i < inputs.size(); ++i) equal = equal && torch::equal(theirs[i], ours[i]);

  // Sampling: one decoding step of 64 rows.
  std::vector<torch::Tensor> rows;
  for (int r = 0; r < 64; ++r) {
    torch::Tensor logits = torch::randn({1300}) * 2;
    const auto kth = std::get<0>(torch::topk(logits, 200)).min();
    rows.push_back(torch::softmax(logits.masked_fill(logits < kth, -INFINITY), 0));
  }
  auto generators = [] {
    std::vector<at::Generator> g;
    for (uint64_t r = 0; r < 64; ++r) g.push_back(at::make_generator<at::CPUGeneratorImpl>(100 + r));
    return g;
  };
  std::vector<int64_t> drawn_theirs(64), drawn_ours(64);
  const double t_sample = best_ms(reps, [&] {
    auto g = generators();
    for (size_t r = 0; r < 64; ++r) drawn_theirs[r] = torch::multinomial(rows[r], 1, false, g[r]).item<int64_t>();
  });
  const double o_sample = best_ms(reps, [&] {
    auto g = generators();
    for (size_t r = 0; r < 64; ++r) drawn_ours[r] = draw_categorical(rows[r], g[r]);
  });
  equal = equal && drawn_theirs == drawn_ours;

  std::printf("%-44s %10s %10s %8s\n", "draws", "torch ms", "ours ms", "speedup");
  std::printf("%-44s %10.2f %10.2f %7.2fx\n", "LoRA dropout masks of one step (p 0.05)", t_dropout, o_dropout,
              t_dropout / o_dropout);
  std::printf("%-44s %10.2f %10.2f %7.2fx\n", "multinomial of one decoding step (64 rows)", t_sample, o_sample,
              t_sample / o_sample);
  std::printf("results equal: %s\n", equal ? "yes" : "NO");
  return equal ? 0 : 1;
}

}  // namespace
}  // namespace mg

int main(int argc, char** argv) {
  mg::start_runtime(argv);
  return mg::run(argc, argv);
}
