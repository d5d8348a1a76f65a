/* Default OpenMP wait policy for the project's executables: PASSIVE unless the user set one.
 *
 * Why: libtorch runs element-wise kernels on libgomp threads but matrix products on
 * OpenBLAS's own pthreads. With libgomp's default policy its idle threads spin after
 * every parallel region and take the cores OpenBLAS's threads need: on 2 cores the
 * LoRA training step runs 1.7x faster with PASSIVE (see README "Performance").
 *
 * How: libgomp reads OMP_WAIT_POLICY once, in its own constructor, before main(). The
 * dynamic loader runs constructors of independent libraries in reverse load order, so
 * this library must come after libgomp in the executable's DT_NEEDED list;
 * mg_link_runtime() in trainer/runtime/CMakeLists.txt links it that way and a test
 * checks libgomp's own report (OMP_DISPLAY_ENV). MG_OMP_WAIT_POLICY_DEFAULTED=1 marks
 * that the policy was not the user's, so benchmarks can run their baselines without it. */
#include <stdlib.h>

__attribute__((constructor)) static void mg_default_omp_wait_policy(void) {
  if (getenv("OMP_WAIT_POLICY")) return;
  setenv("OMP_WAIT_POLICY", "PASSIVE", 1);
  setenv("MG_OMP_WAIT_POLICY_DEFAULTED", "1", 1);
}
