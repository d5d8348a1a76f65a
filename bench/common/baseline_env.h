#pragma once
// Environments for the PyTorch baselines that benchmarks run as child processes.
//
// The project's executables run with trainer/runtime/ (a caching CPU allocator and
// OMP_WAIT_POLICY=PASSIVE by default). A baseline runs twice: in the user's environment
// (what a PyTorch user gets; the policy is removed again when only the runtime set it),
// and with the environment equivalents of the runtime (PASSIVE, and glibc kept from
// returning large blocks to the kernel in place of the allocator), so a table shows how
// much of a ratio is the runtime and how much the kernels.
#include <cstdlib>
#include <string>

namespace mg::bench {

// A command prefix ("env ... ") that restores the user's environment.
inline std::string user_environment() {
  const char* d = std::getenv("MG_OMP_WAIT_POLICY_DEFAULTED");
  return d && std::string(d) == "1" ? "env -u OMP_WAIT_POLICY -u MG_OMP_WAIT_POLICY_DEFAULTED " : "";
}

// A command prefix with the runtime's settings as environment variables.
inline std::string runtime_environment() {
  return "env OMP_WAIT_POLICY=PASSIVE MALLOC_MMAP_MAX_=0 MALLOC_TRIM_THRESHOLD_=68719476736 ";
}

}  // namespace mg::bench
