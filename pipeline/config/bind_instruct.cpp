#include "dataprep/instruct/answer_layout.h"
#include "dataprep/instruct/instruction_builder.h"
#include "pipeline/config/bindings.h"

namespace mg::config {

void bind(Binder& b, InstructOptions& o) {
  b.field("codes", o.codes);
  b.field("motions", o.motions);
  b.field("tokenizer", o.tokenizer);
  b.field("output", o.output);
  b.field("train_tokenizer", o.train_tokenizer);
  b.field("tokenizer_vocab_size", o.tokenizer_vocab_size).min(260).max(1 << 20);
  b.field("tokenizer_code_pieces", o.tokenizer_code_pieces);
  b.field("tasks", o.tasks);
  b.field("reversed_tasks", o.reversed_tasks);
  b.field("key_answer", o.key_answer).one_of({"in_place", "keys_first", "keys_then_motion"});
  b.field("splits", o.splits);
  b.field("captions", o.captions).one_of({"one", "one_per_task", "all"});
  b.field("spans", o.spans).one_of({"honour", "ignore"});
  b.field("min_span_codes", o.min_span_codes).min(1);
  b.field("init_codes", o.init_codes).min(1);
  b.field("last_codes", o.last_codes).min(1);
  b.field("key_min", o.key_min).min(1);
  b.field("key_max", o.key_max).min(o.key_min);
  b.field("predict_min", o.predict_min).greater_than(0.0).max(0.95);
  b.field("predict_max", o.predict_max).min(o.predict_min).max(0.95);
  b.field("max_seq_len", o.max_seq_len).min(3);
  b.field("seed", o.seed).min(int64_t(-1));
  if (!b.loading()) return;
  try {
    parse_task_list(o.tasks);
  } catch (Error& e) {
    throw e.field(b.path_of("tasks"));
  }
  try {
    AnswerLayouts{o};  // the reversed tasks, and their agreement with key_answer
  } catch (Error& e) {
    throw e.field(b.path_of("reversed_tasks"));
  }
  for (const std::string& s : o.splits)
    if (s != "train" && s != "val" && s != "test")
      throw bad_input("unknown split '" + s + "'").field(b.path_of("splits"))
          .hint("splits are train, val, test");
}

}  // namespace mg::config
