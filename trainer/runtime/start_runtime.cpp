#include "trainer/runtime/start_runtime.h"

#include "trainer/runtime/cpu_caching_allocator.h"

namespace mg {

void start_runtime(char** argv, OmpWork work) {
  reexec_with_omp_defaults(argv, work);
  install_cpu_caching_allocator();
}

}  // namespace mg
