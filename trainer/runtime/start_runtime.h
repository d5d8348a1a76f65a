#pragma once
// The first call in main() of an executable that links libtorch directly (benchmarks):
// re-executes once with the OpenMP defaults for the work it does (omp_defaults.h), then
// installs the caching CPU allocator (cpu_caching_allocator.h). `motiongpt` instead splits
// the two between its launcher and libmotiongpt_cli.so.
#include "trainer/runtime/launch_defaults/omp_defaults.h"

namespace mg {

void start_runtime(char** argv, OmpWork work = OmpWork::with_openblas);

}  // namespace mg
