#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, VqvaeOptions& o) {
  b.field("dir", o.dir);
  b.field("weights", o.weights);
  b.section("model", [&](Binder& m) {
    auto& v = o.model;
    m.field("nb_code", v.nb_code).min(2).max(32768);  // codes are stored as int16
    m.field("code_dim", v.code_dim).min(1);
    m.field("width", v.width).min(1);
    m.field("depth", v.depth).min(1);
    m.field("down_t", v.down_t).min(1).max(6);
    m.field("stride_t", v.stride_t).one_of({2});  // nearest x2 upsampling mirrors it
    m.field("dilation_growth", v.dilation_growth).min(1);
    m.field("reverse_dilation", v.reverse_dilation);
    m.field("mu", v.mu).min(0.0).max(0.999999);
  });
  b.section("train", [&](Binder& t) {
    auto& v = o.train;
    t.field("steps", v.steps).min(1);
    t.field("batch", v.batch).min(1);
    t.field("window", v.window).min(1);
    t.field("lr", v.lr).greater_than(0.0);
    t.field("beta1", v.beta1).min(0.0).max(0.999999);
    t.field("beta2", v.beta2).min(0.0).max(0.999999);
    t.field("weight_decay", v.weight_decay).min(0.0);
    t.field("eps", v.eps).greater_than(0.0);
    t.field("warmup_steps", v.warmup_steps).min(0);
    t.field("milestones", v.milestones);
    t.field("gamma", v.gamma).greater_than(0.0);
    t.field("commit_weight", v.commit_weight).min(0.0);
    t.field("vel_weight", v.vel_weight).min(0.0);
    t.field("vel_loss", v.vel_loss).one_of({"velocity", "ric_positions"});
    t.field("conv_algorithm", v.conv_algorithm).one_of({"auto", "winograd", "direct"});
    t.field("log_every", v.log_every).min(1);
    t.field("val_every", v.val_every).min(0);
    t.field("val_max_clips", v.val_max_clips).min(0);
    t.field("checkpoint_every", v.checkpoint_every).min(1);
    t.field("keep_checkpoints", v.keep_checkpoints).min(1);
    t.field("resume", v.resume);
    t.field("allow_resume_mismatch", v.allow_resume_mismatch);
  });
}

}  // namespace mg::config
