#pragma once
// The OpenMP wait-policy default of the project's processes, chosen by the work a process
// does, unless the user chose a policy.
//
// Why: libtorch runs element-wise kernels on libgomp threads but matrix products on
// OpenBLAS's own pthreads. Under libgomp's default policy its idle threads spin for a while
// after every parallel region and take the cores OpenBLAS's threads need: the LoRA training
// step runs much faster with PASSIVE. Where nearly every parallel loop is on libgomp threads
// (the VQ-VAE: oneDNN's convolutions and sgemm, the Winograd transforms) it is the other way
// round: sleeping at the end of each of its many short regions and being woken for the
// next slows the VQ-VAE's training step, so that stage keeps libgomp's own default
// (idle threads spin a few ms, then sleep). Figures: bench/README.md.
//
// How: libgomp reads its environment once, in its constructor, so the variable must be
// set before libgomp is loaded. `motiongpt` is a launcher without libtorch that sets it
// from the verb it was given and then dlopens the real program (pipeline/cli/launcher.cpp);
// `pipeline run` runs a stage whose work differs from its own in a process of its own
// (pipeline/stages/runner.cpp); the benchmarks, which link libtorch directly, re-execute
// themselves once. (A constructor in a library of our own does not work: the loader
// initialises libgomp before it, since libtorch and oneDNN depend on libgomp.) This
// library has no dependencies, so the launcher stays small. Checked by a test through
// libgomp's own report (OMP_DISPLAY_ENV=VERBOSE prints the spin count it derived).
#include <string>

namespace mg {

enum class OmpWork {
  with_openblas,  // matrix products on OpenBLAS's threads beside libgomp's: PASSIVE
  // Nearly every parallel loop on libgomp's threads (the VQ-VAE; OpenBLAS computes only
  // the quantizer's small distance product): libgomp's own default.
  mostly_openmp,
};

// The work of `motiongpt <verb>`: mostly_openmp for vqvae-train, with_openblas for
// everything else (`pipeline` included). tokenize runs the same kernels, but there the
// policy made no difference beyond the noise, and under `pipeline run` a process of its
// own would cost a second start-up.
OmpWork omp_work_of(const std::string& verb);

// True when a process doing `work` would get another OMP_WAIT_POLICY than this process's
// environment holds (never when the user chose the policy).
bool omp_defaults_differ(OmpWork work);

// Sets the environment for `work`: unless the user chose a policy, OMP_WAIT_POLICY=PASSIVE
// (with_openblas) or no OMP_WAIT_POLICY (mostly_openmp), and MG_OMP_WAIT_POLICY_DEFAULTED=1,
// which marks the policy as the project's (a child process may replace it; benchmarks
// give their baselines the user's environment back). Returns whether OMP_WAIT_POLICY
// changed.
bool set_omp_defaults(OmpWork work);

// For programs linked with libgomp: when set_omp_defaults(work) changed the environment,
// re-executes /proc/self/exe with the same arguments. Returns when nothing had to change
// or the exec failed (the program then runs with libgomp's defaults).
void reexec_with_omp_defaults(char** argv, OmpWork work);

}  // namespace mg
