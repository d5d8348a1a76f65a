#pragma once
// The files of `evaluate`: report.json (every value with its 95% interval, null where it
// could not be computed) and report.md
// (the tables a user reads, with the paper's numbers beside ours where it has them), both
// atomic (docs/formats.md#reportjson).
#include <string>

#include "trainer/evaluate/evaluate.h"

namespace mg {

std::string report_markdown(const EvaluateReport& report, const std::string& title);
void write_report(const std::string& dir, const EvaluateReport& report);

}  // namespace mg
