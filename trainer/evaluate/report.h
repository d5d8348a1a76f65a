#pragma once
// Pieces of `evaluate`: summaries over repeats, the evaluator-based metrics, and the
// report files (report.json + report.md).
#include <string>
#include <vector>

#include "trainer/evaluate/evaluate.h"
#include "trainer/evaluate/evaluate_items.h"

namespace mg {

// Values are laid out repeat-major (items per repeat); each metric is the mean over a
// repeat's items, then mean +- 95% interval over repeats.
TaskConsistency summarize_consistency(const std::string& task, const std::vector<double>& recon,
                                      const std::vector<double>& vel, const std::vector<double>& recon_text,
                                      const std::vector<double>& vel_text, const std::vector<double>& recon_vq,
                                      const std::vector<double>& vel_vq, int64_t failures,
                                      int64_t failures_text, int64_t items_per_repeat);

// FID, R-Precision, MM-Dist, Diversity (and MultiModality when mm_texts > 0) with the
// T2M evaluator; without evaluate.evaluator sets report.evaluator_note instead.
void add_evaluator_metrics(const EvaluateJob& job, const MotionsFile& motions,
                           const std::vector<EvalItem>& items, EvaluateReport& report);

// report.json and report.md, atomically. In report.json a value that could not be
// computed (NaN: no item, a degenerate covariance) is null.
void write_report(const std::string& dir, const EvaluateReport& report);

}  // namespace mg
