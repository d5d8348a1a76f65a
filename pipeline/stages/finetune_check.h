#pragma once
// Fine-tuning's validation by generation (finetune.eval_every): the evaluation's own
// measurement (trainer/evaluate) on the first finetune.eval_items val motions, one repeat,
// answered by the model being trained.
#include "pipeline/config/config.h"
#include "trainer/finetune/finetune.h"

namespace mg {

// An empty function when finetune.eval_every is 0. Reads motions.h5, codes.h5 and the
// VQ-VAE (and evaluate.evaluator) when first called, on rank 0 only.
GenerationCheck make_generation_check(const Config& c);
// The files the check reads (for the stage stamp); empty when off.
std::vector<std::string> generation_check_inputs(const Config& c);

}  // namespace mg
