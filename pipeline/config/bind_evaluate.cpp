#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, EvaluateOptions& o) {
  b.field("output", o.output);
  b.field("split", o.split).one_of({"train", "val", "test"});
  b.field("max_items", o.max_items).min(int64_t(0));
  b.field("tasks", o.tasks);
  b.field("repeats", o.repeats).min(int64_t(1)).max(int64_t(100));
  b.field("evaluator", o.evaluator);
  b.field("batch", o.batch).min(int64_t(2));
  b.field("diversity_pairs", o.diversity_pairs).min(int64_t(1));
  b.field("mm_texts", o.mm_texts).min(int64_t(0));
  b.field("mm_generations", o.mm_generations).min(int64_t(2));
  b.field("mm_pairs", o.mm_pairs).min(int64_t(1));
  b.field("report_samples", o.report_samples).min(int64_t(0));
  b.field("ranks", o.ranks).min(1).max(4096);
  b.field("mpirun", o.mpirun);
}

}  // namespace mg::config
