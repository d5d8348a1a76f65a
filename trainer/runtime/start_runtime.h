#pragma once
// The first call in main() of an executable that links libtorch directly (benchmarks):
// re-executes once with the OpenMP defaults (omp_defaults.h), then installs the caching
// CPU allocator (cpu_caching_allocator.h). `motiongpt` instead splits the two between its
// launcher and libmotiongpt_cli.so.

namespace mg {

void start_runtime(char** argv);

}  // namespace mg
