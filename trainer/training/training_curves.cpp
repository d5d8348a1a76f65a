#include "trainer/training/training_curves.h"

#include <cmath>

#include "dataprep/render/png_writer.h"

namespace mg {
namespace {

struct ChartSpec {
  const char* title;
  std::vector<const char*> columns;
};

// Columns that share a chart share a unit; a chart without any value is left out.
const ChartSpec kCharts[] = {
    {"loss", {"loss", "val_loss"}},
    {"reconstruction", {"recon", "val_recon"}},
    {"commitment", {"commit"}},
    {"velocity", {"vel"}},
    {"matching distances", {"pos_dist", "neg_dist"}},
    {"learning rate", {"lr"}},
    {"gradient norm", {"grad_norm"}},
    {"codebook perplexity", {"perplexity", "val_perplexity"}},
    {"codebook usage (val)", {"val_usage"}},
    {"MPJPE (val, m)", {"val_mpjpe_m"}},
    {"R-Precision (val)", {"val_top1", "val_top2", "val_top3"}},
    {"MM-Dist (val)", {"val_mm_dist"}},
    {"validation by generation", {"val_reproduced", "val_gap_closed", "val_r_precision_top3"}},
};

}  // namespace

std::vector<Chart> training_charts(const MetricsTable& m) {
  const std::vector<double> steps = m.column("step");
  std::vector<Chart> charts;
  for (const ChartSpec& spec : kCharts) {
    Chart c{spec.title, "step", {}};
    for (const char* col : spec.columns) {
      const std::vector<double> y = m.column(col);
      bool any = false;
      for (double v : y) any = any || std::isfinite(v);
      if (any) c.series.push_back({col, steps, y});
    }
    if (!c.series.empty()) charts.push_back(std::move(c));
  }
  return charts;
}

void write_training_curves_png(const std::string& metrics_csv, const std::string& png_path) {
  write_png(png_path, render_charts(training_charts(read_metrics_csv(metrics_csv))));
}

}  // namespace mg
