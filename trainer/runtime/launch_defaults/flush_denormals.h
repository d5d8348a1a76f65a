#pragma once
// Subnormal floats flushed to zero for the whole process (x86: MXCSR FTZ and DAZ), unless
// the user sets MG_DENORMALS=keep.
//
// Why: a trained model's softmax gives probabilities below FLT_MIN (exp(-90) and less),
// and they flow on through the backward pass's matrix products. Arithmetic on subnormal
// operands takes a slow microcode path: the demo's base-model pretraining took 247 s
// flushed against 283 s (one back-to-back pair on a machine that drifts by up to 20%), and
// every stage of the demo wrote the same numbers to the last bit (values that small vanish
// in the sums they join; bench/README.md#subnormal-floats).
//
// How: the setting belongs to a thread, and a new thread inherits its creator's (POSIX:
// the floating-point environment is inherited), so the launcher makes it before it loads
// libtorch, whose libgomp and OpenBLAS pools are created after. CUDA kernels are not
// affected. No dependencies, like omp_defaults.h.

namespace mg {

// Sets flush-to-zero and denormals-are-zero on the calling thread unless MG_DENORMALS is
// "keep". Returns whether it did (false as well on CPUs without the control).
bool flush_denormals();

// Whether the calling thread flushes subnormals (to log it, and for tests).
bool denormals_flushed();

}  // namespace mg
