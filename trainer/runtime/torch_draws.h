#pragma once
// libtorch's CPU random draws, reproduced without its per-element dispatch: the same
// values from the same generator, which is left in the state torch would leave it in, so
// nothing a run computes changes (docs/architecture.md#torch-draws-without-dispatch). Why: libtorch built
// without MKL (Debian's) draws dropout's Bernoulli mask and multinomial's exponentials one
// element at a time through a serial TensorIterator kernel, a fifth of a small LoRA
// fine-tuning step and of KV-cache sampling. An MKL build draws other streams: there each
// function below is torch's own op.
#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

namespace mg {

// Whether the functions below reproduce torch's draws for `x`: a float32 CPU tensor and
// a libtorch whose CPU distributions draw from the generator's mt19937 (no MKL).
bool exact_torch_draws(const at::Tensor& x);

// torch::dropout(x, p, /*train=*/true): x * noise with the noise drawn from the default
// CPU generator as torch draws it; the same values and the same autograd graph.
at::Tensor train_dropout(const at::Tensor& x, double p);

// The noise alone, bernoulli(1 - p) / (1 - p) as float32 of x's shape, contiguous.
// Requires exact_torch_draws(x) and 0 < p < 1.
at::Tensor dropout_noise(const at::Tensor& x, double p);

// torch::multinomial(probs, 1, /*replacement=*/false, gen).item() for one row (V) of
// probabilities: the same index, the same draws from `gen` (a CPU generator).
int64_t draw_categorical(const at::Tensor& probs, at::Generator& gen);

}  // namespace mg
