#pragma once
// Line charts of training curves: one description drawn two ways, as a palette image
// for loss.png (people on a terminal) and as inline SVG by report.html's script
// (html_report.h). Series may have gaps (validation columns are sparse).
#include <string>
#include <vector>

#include "dataprep/render/image.h"

namespace mg {

struct ChartSeries {
  std::string name;               // the metrics.csv column
  std::vector<double> x, y;       // same length; only finite points are drawn
};

struct Chart {
  std::string title, x_label;     // e.g. "loss", "step"
  std::vector<ChartSeries> series;
};

// "Nice" axis ticks covering [lo, hi] (1, 2 or 5 times a power of ten), at most ~6.
std::vector<double> chart_ticks(double lo, double hi);

// The charts stacked vertically, each `width` x `height` pixels with axes, ticks, a
// legend and the title; series in blue, orange, green, red.
Image render_charts(const std::vector<Chart>& charts, int width = 640, int height = 240);

}  // namespace mg
