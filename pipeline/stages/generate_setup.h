#pragma once
// Config -> GenerateJob / EvaluateJob: where the model, adapter, VQ-VAE and statistics
// of a run live (shared by the generate and evaluate stages).
#include <string>
#include <vector>

#include "pipeline/config/config.h"
#include "dataprep/render/html_report.h"
#include "trainer/generate/generate.h"

namespace mg {

// Base model = model.dir, adapter = generate.adapter or <finetune.output>/adapter,
// VQ-VAE = generate.vqvae or vqvae.weights, statistics and skeleton from motions.h5.
GenerateJob make_generate_job(const Config& c);
// The files a generation reads (for the stage stamp).
std::vector<std::string> generate_inputs(const Config& c);
// The curves of the run's training stages that have a metrics.csv (fine-tuning, VQ-VAE,
// a trained evaluator), for report.html.
std::vector<ChartGroup> training_curves_of(const Config& c);

}  // namespace mg
