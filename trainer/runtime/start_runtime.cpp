#include "trainer/runtime/start_runtime.h"

#include "trainer/runtime/cpu_caching_allocator.h"
#include "trainer/runtime/launch_defaults/omp_defaults.h"

namespace mg {

void start_runtime(char** argv) {
  reexec_with_omp_defaults(argv);
  install_cpu_caching_allocator();
}

}  // namespace mg
