#pragma once
// The files of `evaluate`: report.json (every value with its 95% interval, null where it
// could not be computed), report.md (the tables a user reads, with the paper's numbers
// beside ours where it has them) and report.html (the same tables, the sample answers
// played beside their ground truth, the training curves), all atomic
// (docs/formats.md#reportjson, #reporthtml).
#include <string>
#include <vector>

#include "dataprep/motion/skeleton.h"
#include "dataprep/render/html_report.h"
#include "trainer/evaluate/evaluate.h"

namespace mg {

// What report.html needs beyond the report: the skeleton and frame rate the samples are
// played with, and the training curves.
struct ReportPageInputs {
  const Skeleton* skeleton = nullptr;
  double fps = 20;
  std::vector<ChartGroup> curves;
};

// The tables of report.md and report.html, in order.
std::vector<ReportTable> report_tables(const EvaluateReport& report);
std::string report_markdown(const EvaluateReport& report, const std::string& title);
HtmlReport report_page(const EvaluateReport& report, const ReportPageInputs& page);
void write_report(const std::string& dir, const EvaluateReport& report, const ReportPageInputs& page);

}  // namespace mg
