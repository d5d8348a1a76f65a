#pragma once
// The device of run.device, checked once for every stage: "cpu", "cuda" (the GPU of
// this rank: its node-local rank, or GPU 0 outside MPI) or "cuda:N".
#include <torch/torch.h>

#include <string>

namespace mg {

// mg::Error (BadInput, field run.device) for an unknown name, or a CUDA device this
// build or machine does not have.
torch::Device resolve_device(const std::string& name, int local_rank = 0);

// Whether this CPU has bfloat16 arithmetic (AVX512-BF16 or AMX-BF16): without it bf16
// products are emulated and slower than float32 (docs/method.md#memory-modes).
bool cpu_has_bf16_arithmetic();

}  // namespace mg
