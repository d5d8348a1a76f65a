#pragma once
// `evaluate:` — metrics and report (issue 7; MOTIONGPT_REFERENCE.md section 7).
#include <cstdint>
#include <string>
#include <vector>

namespace mg {

struct EvaluateOptions {
  std::string output = "evaluate";     // report.md, report.json (relative to run.work_dir)
  std::string split = "test";
  int64_t max_items = 0;               // test motions evaluated (0 = all)
  // Pose consistency (Table 5): tasks with a condition, each also run text-only.
  std::vector<std::string> tasks = {"init", "last", "key"};
  int64_t repeats = 1;                 // full repetitions (the reference: 3; T2M-GPT: 20)
  // T2M evaluator (FID, R-Precision, MM-Dist, Diversity, MultiModality). Without
  // weights these are skipped and the report says so.
  std::string evaluator;               // safetensors from `evaluator-import`; "" = none
  std::string evaluator_mean, evaluator_std;  // .npy evaluator "meta" statistics
  std::string glove_vectors;           // (V, 300) .npy
  std::string glove_words;             // V lines, one word each
  int64_t batch = 32;                  // R-Precision batch size
  int64_t diversity_pairs = 300;
  int64_t mm_texts = 0;                // MultiModality texts (100 in the papers; 0 = off)
  int64_t mm_generations = 30;
  int64_t mm_pairs = 10;
};

}  // namespace mg
