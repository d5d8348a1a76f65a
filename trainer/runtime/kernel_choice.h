#pragma once
// Per-CPU choice between the portable path of an operation (the reference) and its fast
// path (docs/architecture.md#kernel-choice). A fast path has to earn its keep on the CPU
// at hand: the first process that needs the operation on a CPU model times both paths
// (a short autotune), the verdict is cached per CPU model in a JSON file, and later
// processes read it. MOTIONGPT_KERNELS=portable|fast overrides every verdict (tests,
// comparisons); MOTIONGPT_KERNEL_CACHE names the cache file.
#include <functional>
#include <string>

namespace mg {

// One call of each path on a representative shape, best of a few, in seconds.
struct KernelTimes {
  double portable_s = 0;
  double fast_s = 0;
};

// The fast path is taken when it is at least this much faster than the portable one.
constexpr double kFastKernelMargin = 0.95;

// What decides the verdicts, for logs: "MOTIONGPT_KERNELS=fast" when overridden, else
// "the per-CPU kernel choice for <CPU>, cache <file>".
std::string kernel_choice_basis();

// The cache's name of `op` at the process's thread count: "decode_gemv/2@2t".
std::string kernel_choice_key(const std::string& op);

// Whether operation `op` (a name with a version, e.g. "decode_gemv/2": bump it when a
// path changes) takes its fast path on this CPU at the process's thread count. `measure` runs only when neither the
// override nor the cache decides; the verdict is remembered for the process. A cache
// that cannot be read or parsed is logged (naming the file) and rewritten.
bool use_fast_kernel(const std::string& op, const std::function<KernelTimes()>& measure);

// /proc/cpuinfo "model name" (lscpu's Model name), or "unknown CPU".
std::string cpu_model_name();

// $MOTIONGPT_KERNEL_CACHE, else $XDG_CACHE_HOME/motiongpt/kernels.json, else
// $HOME/.cache/motiongpt/kernels.json ("" when none can be formed: nothing is cached).
std::string kernel_cache_path();

// Forgets the process's remembered verdicts (tests).
void reset_kernel_choices();

}  // namespace mg
