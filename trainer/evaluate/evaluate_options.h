#pragma once
// `evaluate:` — metrics and report (docs/method.md#evaluation). Defaults are the paper
// protocol's: the whole test split, 20 repeats, R-Precision in pools of 32, Diversity over
// 300 pairs, MultiModality over 100 texts x 30 generations.
#include <cstdint>
#include <string>
#include <vector>

namespace mg {

struct EvaluateOptions {
  std::string output = "evaluate";     // report.md, report.json, report.html (relative to run.work_dir)
  std::string split = "test";
  int64_t max_items = 0;               // test motions evaluated (0 = all)
  // Pose tasks measured beside text-only (t2m is always measured): each is also asked
  // text-only with the same caption, for Recon / Vel against the same windows.
  std::vector<std::string> tasks = {"init", "last", "key"};
  int64_t repeats = 20;                // full repetitions; mean and 95% interval over them
  // The text-motion evaluator (FID, R-Precision, MM-Dist, Diversity, MultiModality): a
  // folder written by `evaluator-train` or `evaluator-import` ("" = none: the report
  // says these metrics were not computed).
  std::string evaluator;
  int64_t batch = 32;                  // R-Precision pool size
  int64_t diversity_pairs = 300;
  int64_t mm_texts = 100;              // MultiModality texts (0 = off)
  int64_t mm_generations = 30;
  int64_t mm_pairs = 10;
  int64_t report_samples = 3;          // answers shown per task in report.md
  // Launch: like finetune, ranks > 1 re-executes under `<mpirun> -np ranks`; the ranks
  // share the prompts and the report is that of one rank.
  int ranks = 1;
  std::string mpirun = "mpirun";
};

}  // namespace mg
