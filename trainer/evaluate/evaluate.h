#pragma once
// `evaluate`: pose consistency of the conditioned tasks (Table 5 protocol, with and
// without the condition, plus the VQ-VAE floor) and, with evaluator weights, the
// text-to-motion metrics (FID, R-Precision top-1/2/3, MM-Dist, Diversity,
// MultiModality), each over `repeats` runs with 95% intervals. Writes report.json and
// report.md into the output folder.
#include <map>
#include <string>
#include <vector>

#include "dataprep/instruct/instruct_options.h"
#include "trainer/evaluate/evaluate_options.h"
#include "trainer/generate/generate.h"

namespace mg {

struct EvaluateJob {
  GenerateJob generate;         // model, adapter, VQ-VAE, sampling (files are not written)
  std::string motions_path, codes_path;
  EvaluateOptions opts;
  InstructOptions instruct;     // condition sizes (init/last codes, key counts)
  std::string output_dir;
};

struct MetricValue {
  double mean = 0, interval = 0;
};

struct TaskConsistency {
  std::string task;
  int64_t items = 0;
  MetricValue recon, vel;            // with the pose condition
  MetricValue recon_text, vel_text;  // text-only prompt, same caption and windows
  MetricValue recon_vq, vel_vq;      // the VQ-VAE's own reconstruction of the GT codes
  int64_t parse_failures = 0, parse_failures_text = 0;
};

struct EvaluateReport {
  std::vector<TaskConsistency> tasks;
  std::map<std::string, MetricValue> t2m_metrics;  // empty without evaluator weights
  std::string evaluator_note;                      // why t2m metrics are absent
  int64_t items = 0, repeats = 0;
};

EvaluateReport run_evaluate(const EvaluateJob& job);
// The report as Markdown (what report.md holds).
std::string report_markdown(const EvaluateReport& r, const std::string& title);

}  // namespace mg
