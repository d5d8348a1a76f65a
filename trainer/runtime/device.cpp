#include "trainer/runtime/device.h"

#include "core/error.h"

namespace mg {

torch::Device resolve_device(const std::string& name, int local_rank) {
  std::optional<torch::Device> dev;
  try {
    dev = name == "cuda" ? torch::Device(torch::kCUDA, c10::DeviceIndex(local_rank)) : torch::Device(name);
  } catch (const c10::Error&) {
    throw bad_input("unknown device '" + name + "'").field("run.device").hint("cpu, cuda or cuda:N");
  }
  if (dev->is_cpu()) return *dev;
  if (!dev->is_cuda()) throw bad_input("device must be cpu or cuda").field("run.device");
  if (!torch::cuda::is_available())
    throw bad_input("device '" + name + "' requested but CUDA is not available").field("run.device")
        .hint("this libtorch build or machine has no GPU; use cpu");
  const int64_t count = int64_t(torch::cuda::device_count());
  if (dev->has_index() && dev->index() >= count)
    throw bad_input("device " + dev->str() + " requested but this node has " + std::to_string(count) + " GPU(s)")
        .field("run.device").hint("run at most one rank per GPU on each node");
  return *dev;
}

bool cpu_has_bf16_arithmetic() {
#if defined(__x86_64__) && defined(__GNUC__)
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx512bf16") || __builtin_cpu_supports("amx-bf16");
#else
  return false;
#endif
}

}  // namespace mg
