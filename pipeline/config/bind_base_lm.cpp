#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, BaseLmOptions& o) {
  b.field("create", o.create);
  b.field("tokenizer", o.tokenizer);
  b.field("hidden_size", o.hidden_size).min(int64_t(8)).max(int64_t(16384));
  b.field("intermediate_size", o.intermediate_size).min(int64_t(8));
  b.field("layers", o.layers).min(int64_t(1)).max(int64_t(256));
  b.field("heads", o.heads).min(int64_t(1));
  b.field("kv_heads", o.kv_heads).min(int64_t(1));
  b.field("max_positions", o.max_positions).min(int64_t(16));
  b.field("seed", o.seed).min(int64_t(0));
  b.field("pretrain_steps", o.pretrain_steps).min(int64_t(0));
  b.field("pretrain_batch", o.pretrain_batch).min(1);
  b.field("pretrain_micro_batch", o.pretrain_micro_batch).min(1);
  b.field("pretrain_lr", o.pretrain_lr).greater_than(0.0);
  b.field("pretrain_warmup", o.pretrain_warmup).min(int64_t(0));
  b.field("pretrain_max_len", o.pretrain_max_len).min(8);
  b.field("pretrain_copy_share", o.pretrain_copy_share).min(0.0).max(1.0);
  b.field("motions", o.motions);
  b.field("codes", o.codes);
  b.field("ranks", o.ranks).min(1);
  b.field("mpirun", o.mpirun);
}

}  // namespace mg::config
