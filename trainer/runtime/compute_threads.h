#pragma once
// The threads one process computes with: libtorch's intra-op pool and the BLAS's own
// pthreads (OpenBLAS keeps a pool of its own that libtorch's setting does not reach).
// Two ranks on two cores each with two BLAS threads oversubscribe the cores, and the
// idle threads' yielding then costs more than the work on the demo's small models.
namespace mg {

// Sets both pools to `threads` (>= 1). With a BLAS other than OpenBLAS only libtorch's.
void set_compute_threads(int threads);

// `threads` if positive, else this node's cores shared among `local_ranks` processes.
int threads_per_process(int threads, int local_ranks);

}  // namespace mg
