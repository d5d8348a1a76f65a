#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, GenerateOptions& o) {
  b.field("adapter", o.adapter);
  b.field("vqvae", o.vqvae);
  b.field("output", o.output);
  b.field("temperature", o.temperature).min(0.0).max(100.0);
  b.field("top_k", o.top_k).min(int64_t(0));
  b.field("top_p", o.top_p).greater_than(0.0).max(1.0);
  b.field("max_new_tokens", o.max_new_tokens).min(int64_t(1));
  b.field("max_codes", o.max_codes).min(int64_t(1));
  b.field("max_caption_tokens", o.max_caption_tokens).min(int64_t(1)).max(int64_t(1024));
  b.field("caption_temperature", o.caption_temperature).min(0.0).max(100.0);
  b.field("constrained", o.constrained);
  b.field("key_candidates", o.key_candidates).min(int64_t(1)).max(int64_t(64));
  b.field("batch_size", o.batch_size).min(int64_t(1));
  b.field("seed", o.seed).min(int64_t(0));
  b.field("ranks", o.ranks).min(1).max(4096);
  b.field("mpirun", o.mpirun);
  b.field("tasks", o.tasks);
  b.field("samples_per_task", o.samples_per_task).min(int64_t(1));
  b.field("split", o.split).one_of({"train", "val", "test"});
  b.field("render", o.render);
  b.field("bvh", o.bvh);
  b.field("render_size", o.render_size).min(64).max(2048);
}

}  // namespace mg::config
