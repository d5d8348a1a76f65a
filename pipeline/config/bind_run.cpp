#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, RunOptions& o) {
  b.field("name", o.name);
  b.field("work_dir", o.work_dir);
  b.field("seed", o.seed).min(0);
  b.field("device", o.device).one_of({"cpu", "cuda"});
  b.field("threads", o.threads).min(0).max(1024);
  b.field("log_level", o.log_level).one_of({"trace", "debug", "info", "warn", "error"});
}

void bind(Binder& b, Config& c) {
  b.section("run", [&](Binder& s) { bind(s, c.run); });
  b.section("data", [&](Binder& s) { bind(s, c.data); });
  b.section("evaluator_train", [&](Binder& s) { bind(s, c.evaluator_train); });
  b.section("vqvae", [&](Binder& s) { bind(s, c.vqvae); });
  b.section("tokenize", [&](Binder& s) { bind(s, c.tokenize); });
  b.section("instruct", [&](Binder& s) { bind(s, c.instruct); });
  b.section("model", [&](Binder& s) { bind(s, c.model); });
  b.section("base_lm", [&](Binder& s) { bind(s, c.base_lm); });
  b.section("lora", [&](Binder& s) { bind(s, c.lora); });
  b.section("finetune", [&](Binder& s) { bind(s, c.finetune); });
  b.section("generate", [&](Binder& s) { bind(s, c.generate); });
  b.section("evaluate", [&](Binder& s) { bind(s, c.evaluate); });
}

}  // namespace mg::config
