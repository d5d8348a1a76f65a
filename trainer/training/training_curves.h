#pragma once
// The curves of a training run, from its metrics.csv (any recipe: finetune, vqvae-train,
// evaluator-train): one chart per quantity that the file has values of — loss with its
// validation loss, the recipe's parts of the loss, learning rate, gradient norm,
// codebook perplexity and usage, validation MPJPE, validation by generation — drawn as
// loss.png here and as inline SVG in report.html (dataprep/render/html_report.h).
#include <string>
#include <vector>

#include "dataprep/render/chart.h"
#include "trainer/training/metrics_csv.h"

namespace mg {

std::vector<Chart> training_charts(const MetricsTable& metrics);

// Reads `metrics_csv` and writes its charts as a PNG (atomically). mg::Error (BadInput)
// naming the file when it is malformed.
void write_training_curves_png(const std::string& metrics_csv, const std::string& png_path);

}  // namespace mg
