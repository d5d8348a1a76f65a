#pragma once
// `generate` under mpirun (docs/method.md#generation-on-several-ranks): rank r of W
// generates prompts r, r + W, … and writes their sample folders; rank 0 gets every
// sample's index entry back in prompt order. A prompt's sampling stream depends on the
// prompt alone (PromptSpec::seed_key), so every sample is the one a single process makes.
#include <vector>

#include "core/json.h"
#include "trainer/generate/generate.h"

namespace mg {

class Communicator;

// Collective. Every rank passes the same prompts. Loading the model and each rank's
// share run under run_agreed: a failure on one rank fails every rank. Returns the index
// entries (sample_index_entry) of all prompts on rank 0, nothing on the others.
std::vector<Json> generate_sharded(const GenerateJob& job, const std::vector<PromptSpec>& prompts,
                                   Communicator& comm);

}  // namespace mg
