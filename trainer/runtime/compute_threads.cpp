#include "trainer/runtime/compute_threads.h"

#include <dlfcn.h>
#include <torch/torch.h>

#include <algorithm>
#include <thread>

namespace mg {

void set_compute_threads(int threads) {
  threads = std::max(1, threads);
  torch::set_num_threads(threads);
  // Only if OpenBLAS is already loaded (it is libtorch's libblas.so.3 here); never loads it.
  if (void* h = dlopen("libopenblas.so.0", RTLD_NOW | RTLD_NOLOAD)) {
    using set_fn = void (*)(int);
    if (auto set = reinterpret_cast<set_fn>(dlsym(h, "openblas_set_num_threads"))) set(threads);
    dlclose(h);
  }
}

int threads_per_process(int threads, int local_ranks) {
  if (threads > 0) return threads;
  const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, cores / std::max(1, local_ranks));
}

}  // namespace mg
