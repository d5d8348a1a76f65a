#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, EvaluatorTrainOptions& o) {
  b.field("enabled", o.enabled);
  b.field("motions", o.motions);
  b.field("output", o.output);
  b.field("glove_vectors", o.glove_vectors);
  b.field("glove_words", o.glove_words);
  b.field("min_word_count", o.min_word_count).min(1);
  b.field("word_dim", o.word_dim).min(1);
  b.field("text_hidden", o.text_hidden).min(1);
  b.field("movement_hidden", o.movement_hidden).min(1);
  b.field("movement_latent", o.movement_latent).min(1);
  b.field("motion_hidden", o.motion_hidden).min(1);
  b.field("embedding", o.embedding).min(1);
  b.field("movement_steps", o.movement_steps).min(int64_t(0));
  b.field("movement_batch", o.movement_batch).min(1);
  b.field("movement_window", o.movement_window).min(8);
  b.field("movement_lr", o.movement_lr).greater_than(0.0);
  b.field("sparsity", o.sparsity).min(0.0);
  b.field("smoothness", o.smoothness).min(0.0);
  b.field("steps", o.steps).min(int64_t(1));
  b.field("global_batch", o.global_batch).min(2);
  b.field("micro_batch", o.micro_batch).min(2);
  b.field("lr", o.lr).greater_than(0.0);
  b.field("margin", o.margin).greater_than(0.0);
  b.field("min_frames", o.min_frames).min(4);
  b.field("max_frames", o.max_frames).min(8);
  b.field("max_words", o.max_words).min(1);
  b.field("grad_clip", o.grad_clip).min(0.0);
  b.field("val_every", o.val_every).min(int64_t(0));
  b.field("log_every", o.log_every).min(int64_t(1));
  b.field("checkpoint_every", o.checkpoint_every).min(int64_t(0));
  b.field("keep_last", o.keep_last).min(1);
  b.field("resume", o.resume);
  b.field("allow_resume_mismatch", o.allow_resume_mismatch);
  b.field("ranks", o.ranks).min(1);
  b.field("mpirun", o.mpirun);
}

}  // namespace mg::config
