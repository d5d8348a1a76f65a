#include "trainer/runtime/launch_defaults/omp_defaults.h"

#include <unistd.h>

#include <cstdlib>

namespace mg {

bool set_omp_defaults() {
  if (std::getenv("OMP_WAIT_POLICY")) return false;
  setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
  setenv("MG_OMP_WAIT_POLICY_DEFAULTED", "1", 1);
  return true;
}

void reexec_with_omp_defaults(char** argv) {
  if (set_omp_defaults()) execv("/proc/self/exe", argv);
}

}  // namespace mg
