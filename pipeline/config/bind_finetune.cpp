#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, FinetuneOptions& o) {
  b.field("instructions", o.instructions);
  b.field("output", o.output);
  b.field("train_split", o.train_split);
  b.field("val_split", o.val_split);
  b.field("ranks", o.ranks).min(1).max(4096);
  b.field("mpirun", o.mpirun);
  b.field("steps", o.steps).min(int64_t(1));
  b.field("global_batch", o.global_batch).min(1);
  b.field("micro_batch", o.micro_batch).min(1);
  b.field("max_seq_len", o.max_seq_len).min(2);
  b.field("group_by_length", o.group_by_length);
  b.field("activation_checkpointing", o.activation_checkpointing);
  b.field("loss_on", o.loss_on).one_of({"response", "all"});
  b.field("answer_noise", o.answer_noise).min(0.0).max(0.9);
  b.field("key_list_weight", o.key_list_weight).min(1).max(100);
  b.field("lr", o.lr).greater_than(0.0);
  b.field("min_lr", o.min_lr).min(0.0);
  b.field("schedule", o.schedule).one_of({"constant", "cosine"});
  b.field("warmup_steps", o.warmup_steps).min(int64_t(0));
  b.field("weight_decay", o.weight_decay).min(0.0);
  b.field("beta1", o.beta1).min(0.0).max(0.999999);
  b.field("beta2", o.beta2).min(0.0).max(0.999999999);
  b.field("eps", o.eps).greater_than(0.0);
  b.field("grad_clip", o.grad_clip).min(0.0);
  b.field("val_every", o.val_every).min(int64_t(0));
  b.field("val_examples", o.val_examples).min(int64_t(0));
  b.field("log_every", o.log_every).min(int64_t(1));
  b.field("checkpoint_every", o.checkpoint_every).min(int64_t(0));
  b.field("keep_last", o.keep_last).min(1);
  b.field("eval_every", o.eval_every).min(int64_t(0));
  b.field("eval_items", o.eval_items).min(int64_t(1));
  b.field("best_metric", o.best_metric)
      .one_of({"val_loss", "val_reproduced", "val_gap_closed", "val_r_precision_top3"});
  b.field("resume", o.resume);
  b.field("allow_resume_mismatch", o.allow_resume_mismatch);
}

}  // namespace mg::config
