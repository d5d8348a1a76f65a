#pragma once
// Subnormal floats flushed to zero for the whole process (x86: MXCSR FTZ and DAZ), unless
// the user sets MG_DENORMALS=keep (`flush`, empty or unset: flush; anything else is refused).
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

enum class DenormalsSetting {
  flushed,    // FTZ and DAZ set on the calling thread
  kept,       // MG_DENORMALS=keep, or a CPU without the control
  bad_value,  // MG_DENORMALS holds something else: nothing changed, the caller refuses to run
};

// Sets flush-to-zero and denormals-are-zero on the calling thread unless MG_DENORMALS is
// "keep"; a value other than "keep", "flush" or empty is refused (a typo must not silently
// give the other behaviour).
DenormalsSetting flush_denormals();

// Whether the calling thread flushes subnormals (to log it, and for tests).
bool denormals_flushed();

}  // namespace mg
