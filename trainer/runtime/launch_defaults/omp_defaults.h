#pragma once
// The OpenMP wait-policy default of the project's executables: PASSIVE unless the user
// chose a policy.
//
// Why: libtorch runs element-wise kernels on libgomp threads but matrix products on
// OpenBLAS's own pthreads. Under libgomp's default policy its idle threads spin for a while
// after every parallel region and take the cores OpenBLAS's threads need: the LoRA training
// step runs much faster with PASSIVE (figures: bench/README.md).
//
// How: libgomp reads its environment once, in its constructor, so the variable must be
// set before libgomp is loaded. `motiongpt` is a launcher without libtorch that sets it
// and then dlopens the real program (pipeline/cli/launcher.cpp); the benchmarks, which
// link libtorch directly, re-execute themselves once. (A constructor in a library of our
// own does not work: the loader initialises libgomp before it, since libtorch and oneDNN
// depend on libgomp.) This library has no dependencies, so the launcher stays small.
// Checked by a test through libgomp's own report (OMP_DISPLAY_ENV=VERBOSE prints the
// spin count it derived).

namespace mg {

// Sets OMP_WAIT_POLICY=PASSIVE and MG_OMP_WAIT_POLICY_DEFAULTED=1 (so benchmarks can give
// their baselines the user's environment back) when OMP_WAIT_POLICY is unset. Returns
// whether it changed the environment.
bool set_omp_defaults();

// For programs linked with libgomp: when set_omp_defaults() changed the environment,
// re-executes /proc/self/exe with the same arguments. Returns when nothing had to change
// or the exec failed (the program then runs with libgomp's defaults).
void reexec_with_omp_defaults(char** argv);

}  // namespace mg
